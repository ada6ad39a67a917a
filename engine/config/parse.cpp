// YAML -> Config. Every node's type is checked before it is read (yaml-cpp's as<>() would
// throw or convert silently); every yaml-cpp exception becomes an InputError with the file
// and line, so any bytes as input give a message, never a crash.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include "common/errors.hpp"
#include "config/load.hpp"

namespace chutewave {

namespace {

// Larger than any sensible config, small enough that no input can make parsing slow.
constexpr std::size_t max_config_bytes = 1 << 20;

std::string printable(std::string_view s) {
  // Values are echoed in messages; fuzzed bytes must not turn them into garbage.
  std::string out;
  for (char c : s.substr(0, 40)) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out += c;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    }
  }
  if (s.size() > 40) out += "...";
  return out;
}

std::string where(const std::string& origin, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  if (m.is_null() || m.line < 0) return origin;
  return origin + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string what_is(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Scalar:
      return (node.Tag() == "!" ? "the string \"" : "'") + printable(node.Scalar()) +
             (node.Tag() == "!" ? "\"" : "'");
    default:
      return "nothing";
  }
}

class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& msg) const {
    throw InputError(where(origin_, node) + ": " + key + ": " + msg, key);
  }

  // Checks that `node` is a mapping whose keys are plain names from `valid`, each once.
  std::vector<std::pair<std::string, YAML::Node>> mapping(
      const YAML::Node& node, const std::string& path,
      const std::vector<std::string>& valid) const {
    std::string list;
    for (const auto& k : valid) list += (list.empty() ? "" : ", ") + k;
    if (!node.IsMap())
      fail(node, path, "expected a mapping with keys " + list + ", got " + what_is(node));
    std::vector<std::pair<std::string, YAML::Node>> entries;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar())
        fail(key, path, "a key is " + what_is(key) + "; keys are plain names: " + list);
      const std::string name = key.Scalar();
      const std::string full = path.empty() ? name : path + "." + name;
      if (std::find(valid.begin(), valid.end(), name) == valid.end()) {
        throw InputError(where(origin_, key) + ": unknown key '" + printable(full) +
                             "'; valid keys " + (path.empty() ? "at the top level" : "in " + path) +
                             ": " + list,
                         printable(full));
      }
      for (const auto& e : entries) {
        if (e.first == name) fail(key, full, "duplicate key");
      }
      entries.emplace_back(name, it->second);
    }
    return entries;
  }

  double number(const YAML::Node& node, const std::string& key, const char* unit) const {
    const std::string expected =
        std::string("expected a number") + (*unit ? " (" : "") + unit + (*unit ? ")" : "");
    // A quoted scalar (tag "!") is a string, even if it looks like a number.
    if (!node.IsScalar() || node.Tag() == "!") fail(node, key, expected + ", got " + what_is(node));
    std::string_view s = node.Scalar();
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
      fail(node, key, expected + ", got " + what_is(node));
    }
    if (!std::isfinite(value)) fail(node, key, "expected a finite number, got " + what_is(node));
    return value;
  }

  template <class Int>
  Int integer(const YAML::Node& node, const std::string& key) const {
    const std::string range = "an integer in " + std::to_string(std::numeric_limits<Int>::min()) +
                              " .. " + std::to_string(std::numeric_limits<Int>::max());
    if (!node.IsScalar() || node.Tag() == "!")
      fail(node, key, "expected " + range + ", got " + what_is(node));
    std::string_view s = node.Scalar();
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    Int value = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
      fail(node, key, "expected " + range + ", got " + what_is(node));
    }
    return value;
  }

  std::string string(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a string, got " + what_is(node));
    return node.Scalar();
  }

  // A wall: one of the paper's names, or the mapping of its parameters (the wall grammar,
  // config/wall_grammar.hpp).
  WallSpec wall(const YAML::Node& node, const std::string& key) const {
    std::string names, keys;
    for (const auto& n : named_walls()) names += std::string(n.name) + ", ";
    for (const auto& r : wall_keys()) {
      keys += (keys.empty() ? "" : ", ") + std::string(r.key);
      if (r.type == WallValue::word) keys += " (" + words_text(r) + ")";
    }
    const std::string valid =
        "valid: " + names + "or a mapping of " + keys + " (`chute walls --json` lists them)";
    if (node.IsMap()) return custom_wall(node, key);
    if (!node.IsScalar())
      fail(node, key, "expected a wall kind, got " + what_is(node) + "; " + valid);
    for (std::size_t i = 0; i < named_walls().size(); ++i) {
      if (node.Scalar() == named_walls()[i].name) return static_cast<WallKind>(i);
    }
    fail(node, key, "unknown wall kind " + what_is(node) + "; " + valid);
  }

  WallSpec custom_wall(const YAML::Node& node, const std::string& key) const {
    WallSpec w(WallKind::custom);
    std::vector<std::string> valid;
    for (const auto& r : wall_keys()) valid.emplace_back(r.key);
    std::vector<std::pair<const WallKeyRule*, YAML::Node>> given;
    for (const auto& [k, v] : mapping(node, key, valid)) {
      const std::string full = key + "." + k;
      const WallKeyRule& rule = wall_key(k);
      given.emplace_back(&rule, v);
      if (rule.type == WallValue::word) {
        const int i = word_index(rule, string(v, full));
        if (i < 0) {
          fail(v, full,
               "unknown " + k + " " + what_is(v) + "; valid: " + words_text(rule) + " (" +
                   std::string(rule.meaning) + ")");
        }
        if (k == "geometry") w.geometry = static_cast<WallGeometry>(i);
        if (k == "lattice") w.lattice = static_cast<WallLattice>(i);
        if (k == "rows") w.rows = static_cast<LatticeRows>(i);
        if (k == "fit") w.fit = static_cast<LatticeFit>(i);
      } else if (rule.type == WallValue::integer) {
        w.seed = integer<unsigned long long>(v, full);  // the one integer key
      } else {
        const double x = number(v, full, std::string(rule.unit).c_str());
        if (k == "friction") w.friction = x;
        if (k == "diameter") w.diameter = x;
        if (k == "spacing") w.spacing = x;
        if (k == "polydispersity") w.polydispersity = x;
        if (k == "target_coverage") w.target_coverage = x;
      }
    }
    const auto has = [&](std::string_view k) {
      return std::any_of(given.begin(), given.end(),
                         [&](const auto& g) { return g.first->key == k; });
    };
    for (const auto& r : wall_keys()) {
      if (r.required && !has(r.key)) {
        fail(node, key + "." + std::string(r.key),
             "missing; valid: " + (r.type == WallValue::word
                                       ? words_text(r)
                                       : "a number, " + range_text(r, std::string(r.key))));
      }
    }
    std::string flat_keys;
    for (const auto& r : wall_keys())
      if (r.geometry.empty()) flat_keys += (flat_keys.empty() ? "" : ", ") + std::string(r.key);
    for (const auto& [rule, v] : given) {
      if (w.geometry != WallGeometry::bumpy && rule->geometry == "bumpy") {
        fail(v, key + "." + std::string(rule->key),
             "belongs to bumpy walls only; valid keys of a flat wall: " + flat_keys);
      }
      if (w.geometry != WallGeometry::bumpy || rule->lattices.empty()) continue;
      const std::string_view lattice = to_string(w.lattice);
      if (std::find(rule->lattices.begin(), rule->lattices.end(), lattice) ==
          rule->lattices.end()) {
        std::string takes;
        for (const auto l : rule->lattices) takes += (takes.empty() ? "" : " or ") + std::string(l);
        fail(v, key + "." + std::string(rule->key),
             "does not apply to a " + std::string(lattice) +
                 " lattice; valid: " + std::string(rule->key) + " with lattice: " + takes);
      }
    }
    return w;
  }

  std::vector<double> numbers(const YAML::Node& node, const std::string& key,
                              const char* unit) const {
    if (!node.IsSequence()) fail(node, key, "expected a sequence of numbers, got " + what_is(node));
    std::vector<double> out;
    for (std::size_t i = 0; i < node.size(); ++i) {
      out.push_back(number(node[i], key + "[" + std::to_string(i) + "]", unit));
    }
    return out;
  }

 private:
  std::string origin_;
};

// time.settle: {window, max, precision}.
SettleSpec read_settle(const YAML::Node& node, const Reader& r) {
  SettleSpec s;
  bool given_window = false, given_max = false;
  for (const auto& [k, v] : r.mapping(node, "time.settle", {"window", "max", "precision"})) {
    const std::string key = "time.settle." + k;
    if (k == "window") s.window = r.number(v, key, "s");
    if (k == "max") s.max = r.number(v, key, "s");
    if (k == "precision") s.precision = r.number(v, key, "fraction");
    given_window = given_window || k == "window";
    given_max = given_max || k == "max";
  }
  // No default run length: a rule says how long its windows are and how long it may go.
  for (const auto& [given, key] :
       {std::pair{given_window, "time.settle.window"}, std::pair{given_max, "time.settle.max"}}) {
    if (!given) r.fail(node, key, "missing; valid: time.settle needs window and max (s)");
  }
  return s;
}

Config read_config(const YAML::Node& root, const Reader& r, bool& analysis_given) {
  Config c;
  // An empty document is an empty mapping: every key takes its default.
  if (root.IsNull()) return c;
  bool snapshots_given = false;
  for (const auto& [key, node] : r.mapping(root, "",
                                           {"seed", "box", "walls", "particles", "contact", "bumpy",
                                            "gravity", "time", "output", "analysis"})) {
    if (key == "analysis") {
      analysis_given = true;  // parse_config reads it with the analysis library's own parser
    } else if (key == "seed") {
      c.seed = r.integer<unsigned long long>(node, "seed");
    } else if (key == "box") {
      for (const auto& [k, v] : r.mapping(node, "box", {"lx", "ly", "lz"})) {
        double& dst = k == "lx" ? c.box.lx : k == "ly" ? c.box.ly : c.box.lz;
        dst = r.number(v, "box." + k, "m");
      }
    } else if (key == "walls") {
      for (const auto& [k, v] : r.mapping(node, "walls", {"lo", "hi"})) {
        (k == "lo" ? c.walls.lo : c.walls.hi) = r.wall(v, "walls." + k);
      }
    } else if (key == "particles") {
      auto& p = c.particles;
      for (const auto& [k, v] : r.mapping(
               node, "particles",
               {"diameter", "polydispersity", "density", "phi", "initial", "release_speed"})) {
        const std::string full = "particles." + k;
        if (k == "diameter") p.diameter = r.number(v, full, "m");
        if (k == "polydispersity") p.polydispersity = r.number(v, full, "");
        if (k == "density") p.density = r.number(v, full, "kg/m^3");
        if (k == "phi") p.phi = r.number(v, full, "solid fraction");
        if (k == "release_speed") p.release_speed = r.number(v, full, "m/s");
        if (k == "initial") {
          for (const auto& [ik, iv] : r.mapping(v, full, {"file", "phi", "replicate", "perturb"})) {
            const std::string ikey = full + "." + ik;
            if (ik == "file") p.initial_file = r.string(iv, ikey);
            if (ik == "phi") p.initial_phi = r.number(iv, ikey, "solid fraction");
            if (ik == "perturb") p.initial_perturb = r.number(iv, ikey, "m/s");
            if (ik == "replicate") {
              const std::string valid = "expected two positive integers [nx, ny]";
              if (!iv.IsSequence() || iv.size() != 2)
                r.fail(iv, ikey, valid + ", got " + what_is(iv));
              for (std::size_t i = 0; i < 2; ++i) {
                p.initial_replicate[i] =
                    r.integer<int>(iv[i], ikey + "[" + std::to_string(i) + "]");
              }
            }
          }
          if (!p.initial_file)
            r.fail(v, full + ".file",
                   "missing; valid: {file: RUN.h5 | CHECKPOINT.h5 | particles.csv, phi: target, "
                   "replicate: [nx, ny], perturb: m/s}");
        }
      }
    } else if (key == "contact") {
      auto& cp = c.contact;
      for (const auto& [k, v] :
           r.mapping(node, "contact", {"kappa_n", "kappa_t", "gamma_n", "gamma_t", "mu"})) {
        const std::string full = "contact." + k;
        if (k == "kappa_n") cp.kappa_n = r.number(v, full, "N/m^1.5");
        if (k == "kappa_t") cp.kappa_t = r.number(v, full, "N/m^1.5");
        if (k == "gamma_n") cp.gamma_n = r.number(v, full, "N s/m^1.25");
        if (k == "gamma_t") cp.gamma_t = r.number(v, full, "N s/m^1.25");
        if (k == "mu") cp.mu = r.number(v, full, "");
      }
    } else if (key == "bumpy") {
      for (const auto& [k, v] : r.mapping(node, "bumpy", {"diameter", "spacing"})) {
        (k == "diameter" ? c.bumpy.diameter : c.bumpy.spacing) = r.number(v, "bumpy." + k, "m");
      }
    } else if (key == "gravity") {
      const auto g = r.numbers(node, "gravity", "m/s^2");
      if (g.size() != 3) {
        r.fail(node, "gravity",
               "expected 3 components [gx, gy, gz], got " + std::to_string(g.size()));
      }
      std::copy(g.begin(), g.end(), c.gravity.begin());
    } else if (key == "time") {
      for (const auto& [k, v] : r.mapping(node, "time", {"dt", "t_end", "settle"})) {
        if (k == "settle") {
          c.time.settle = read_settle(v, r);
        } else {
          (k == "dt" ? c.time.dt : c.time.t_end) = r.number(v, "time." + k, "s");
        }
      }
    } else if (key == "output") {
      auto& o = c.output;
      for (const auto& [k, v] :
           r.mapping(node, "output",
                     {"sample_every", "wall_layer", "profile_bins", "profile_every",
                      "profile_window", "profile_window_every", "snapshots", "checkpoint_every"})) {
        const std::string full = "output." + k;
        if (k == "sample_every") o.sample_every = r.number(v, full, "s");
        if (k == "wall_layer") o.wall_layer = r.number(v, full, "m");
        if (k == "profile_bins") o.profile_bins = r.integer<int>(v, full);
        if (k == "profile_every") o.profile_every = r.number(v, full, "s");
        if (k == "profile_window") {
          const std::vector<double> w = r.numbers(v, full, "s");
          if (w.size() != 2) {
            r.fail(v, full, "expected [t0, t1] (s), got " + std::to_string(w.size()) + " values");
          }
          o.profile_window = std::array<double, 2>{w[0], w[1]};
        }
        if (k == "profile_window_every") o.profile_window_every = r.number(v, full, "s");
        if (k == "checkpoint_every") o.checkpoint_every = r.number(v, full, "s of wall-clock time");
        if (k == "snapshots") {
          o.snapshots = r.numbers(v, full, "s");
          snapshots_given = true;
        }
      }
    }
  }
  // Default snapshots follow the run's length: start, middle, end (= design's [0, 0.5, 1.0]
  // at the default t_end), so a short run needs no snapshot list of its own.
  if (!snapshots_given) c.output.snapshots = {0.0, 0.5 * c.time.t_end, c.time.t_end};
  return c;
}

}  // namespace

Config parse_config(const std::string& yaml_text, const std::string& origin) {
  if (yaml_text.size() > max_config_bytes) {
    throw InputError(origin + ": " + std::to_string(yaml_text.size()) +
                     " bytes is too large for a run config (at most " +
                     std::to_string(max_config_bytes) + ")");
  }
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(yaml_text);
  } catch (const YAML::Exception& e) {
    const std::string at = e.mark.is_null() ? origin
                                            : origin + ":" + std::to_string(e.mark.line + 1) + ":" +
                                                  std::to_string(e.mark.column + 1);
    throw InputError(at + ": malformed YAML: " + e.msg);
  } catch (const std::exception& e) {
    throw InputError(origin + ": malformed YAML: " + e.what());
  }
  if (docs.size() > 1) {
    throw InputError(origin + ": holds " + std::to_string(docs.size()) +
                     " YAML documents; a run config is one");
  }
  Config c;
  bool analysis_given = false;
  try {
    c = docs.empty() ? Config{} : read_config(docs.front(), Reader(origin), analysis_given);
    if (docs.empty()) c.output.snapshots = {0.0, 0.5 * c.time.t_end, c.time.t_end};
  } catch (const YAML::Exception& e) {
    // Not expected after the type checks above; kept so no yaml-cpp error escapes.
    throw InputError(origin + ": unreadable config: " + e.msg);
  }
  c.source_yaml = yaml_text;
  // The same parser and checks as chute-analyze's --config, so the settle test and the
  // analysis read one set of thresholds the same way (it names origin and analysis.<key>).
  if (analysis_given) c.analysis = analysis::parse_analysis_config(yaml_text, origin);
  try {
    validate(c);
  } catch (const InputError& e) {
    throw InputError(origin + ": " + e.what(), e.key());
  }
  return c;
}

WallSpec parse_wall(const std::string& yaml_text, const std::string& origin,
                    const std::string& key) {
  if (yaml_text.size() > max_config_bytes)
    throw InputError(origin + ": " + std::to_string(yaml_text.size()) +
                     " bytes is too large for a wall");
  YAML::Node node;
  try {
    node = YAML::Load(yaml_text);
    return Reader(origin).wall(node, key);
  } catch (const YAML::Exception& e) {
    const std::string at = e.mark.is_null() ? origin
                                            : origin + ":" + std::to_string(e.mark.line + 1) + ":" +
                                                  std::to_string(e.mark.column + 1);
    throw InputError(at + ": malformed YAML: " + e.msg);
  }
}

Config load_config(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path + ": is a directory, expected a YAML run config file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the config file for reading");
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_config_bytes) break;  // parse_config reports the size
  }
  if (in.bad()) throw InputError(path + ": read error");
  Config c = parse_config(text, path);
  if (c.particles.initial_file && !c.particles.initial_file->empty()) {
    std::filesystem::path f(*c.particles.initial_file);
    if (f.is_relative()) {
      c.particles.initial_file =
          (std::filesystem::path(path).parent_path() / f).lexically_normal().string();
    }
  }
  return c;
}

}  // namespace chutewave
