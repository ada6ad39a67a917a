// The wall grammar's table, and what reads a wall through it: wall_params() (a wall as it
// acts), wall_label(), wall_class() and the JSON of `chute walls --json`.
#include "config/wall_grammar.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/number_text.hpp"
#include "config/config.hpp"

namespace chutewave {

namespace {

const std::vector<std::string_view> bumpy_lattices{"hex", "square"};

}  // namespace

const std::vector<WallKeyRule>& wall_keys() {
  static const std::vector<WallKeyRule> keys{
      {.key = "geometry",
       .type = WallValue::word,
       .words = {"flat", "bumpy"},
       .required = true,
       .meaning = "a flat plane, or a layer of fixed spheres centred in the wall plane"},
      {.key = "friction",
       .min = 0.0,
       .required = true,
       .meaning = "Coulomb friction coefficient mu_w at the wall; 0 = smooth (normal force only), "
                  "0.5 = table 1's mu",
       .range_note = "0 = smooth: normal force only"},
      {.key = "diameter",
       .min = 0.0,
       .min_open = true,
       .default_from = "bumpy.diameter",
       .geometry = "bumpy",
       .unit = "m",
       .meaning = "wall sphere diameter d_w (random: the nominal one); the largest wall spheres, "
                  "d_w (1 + polydispersity), at most 0.4 box.lx and 0.4 box.ly"},
      {.key = "spacing",
       .min = 0.0,
       .min_open = true,
       .default_from = "bumpy.spacing",
       .geometry = "bumpy",
       .lattices = bumpy_lattices,
       .unit = "m",
       .meaning = "centre spacing a of the lattice before it is fitted to the periodic box; at "
                  "least diameter (wall spheres do not overlap), at most box.lx/2 and box.ly/2"},
      {.key = "lattice",
       .type = WallValue::word,
       .words = {"hex", "square", "random"},
       .default_word = "hex",
       .geometry = "bumpy",
       .meaning = "the layer: hexagonal close packing (the paper's), a square lattice, or a "
                  "disordered dense monolayer of polydisperse spheres"},
      {.key = "rows",
       .type = WallValue::word,
       .words = {"x", "y"},
       .default_word = "x",
       .geometry = "bumpy",
       .lattices = {"hex"},
       .meaning = "which way the close-packed rows run: x (across the flow) or y (along it)"},
      {.key = "fit",
       .type = WallValue::word,
       .words = {"stretch", "compress", "nearest"},
       .default_word = "stretch",
       .geometry = "bumpy",
       .lattices = bumpy_lattices,
       .meaning = "how the lattice is made periodic in the box: spacing stretched (fewer "
                  "spheres, gaps), compressed (neighbours overlap: a smoother wall), or "
                  "whichever changes it less, in each direction on its own"},
      {.key = "polydispersity",
       .min = 0.0,
       .max = 1.0,
       .max_open = true,
       .default_from = "particles.polydispersity",
       .geometry = "bumpy",
       .lattices = {"random"},
       .meaning = "wall sphere diameters uniform in [d_w(1-p), d_w(1+p)]",
       .range_note = "diameters in [d_w(1-p), d_w(1+p)], all positive"},
      {.key = "target_coverage",
       .min = 0.0,
       .max = max_target_coverage,
       .min_open = true,
       .default_number = default_target_coverage,
       .geometry = "bumpy",
       .lattices = {"random"},
       .meaning = "target fraction of the wall plane under the spheres' equators",
       .range_note = "a disordered monolayer jams near 0.84"},
      {.key = "seed",
       .type = WallValue::integer,
       .min = 0.0,
       .default_from = "seed",
       .geometry = "bumpy",
       .lattices = {"random"},
       .meaning = "the layer's seed (mixed with the wall's side, so lo and hi differ); by "
                  "default the run's, so each seed is another layer"},
  };
  return keys;
}

const std::vector<WallKeyRule>& wall_inherited_keys() {
  static const std::vector<WallKeyRule> keys{
      {.key = "contact.mu",
       .min = 0.0,
       .default_number = ContactParams{}.mu,
       .meaning = "Coulomb friction coefficient of the particles; flat-rough's friction"},
      {.key = "bumpy.diameter",
       .min = 0.0,
       .min_open = true,
       .default_number = BumpySpec{}.diameter,
       .unit = "m",
       .meaning = "bumpy-smooth's wall sphere diameter, and every bumpy wall's default"},
      {.key = "bumpy.spacing",
       .min = 0.0,
       .min_open = true,
       .default_number = BumpySpec{}.spacing,
       .unit = "m",
       .meaning = "bumpy-smooth's centre spacing, and every hex or square wall's default"},
      {.key = "particles.polydispersity",
       .min = 0.0,
       .max = 1.0,
       .max_open = true,
       .default_number = ParticleSpec{}.polydispersity,
       .meaning = "particle diameters uniform in [d(1-p), d(1+p)]; a random wall layer's default",
       .range_note = "diameters in [d(1-p), d(1+p)], all positive"},
      {.key = "seed",
       .type = WallValue::integer,
       .min = 0.0,
       .default_number = static_cast<double>(Config{}.seed),
       .meaning = "the run's seed; a random wall layer's default"},
  };
  return keys;
}

const WallKeyRule& wall_key(std::string_view key) {
  for (const auto& r : wall_keys())
    if (r.key == key) return r;
  for (const auto& r : wall_inherited_keys())
    if (r.key == key) return r;
  throw std::out_of_range("no wall grammar key " + std::string(key));
}

const std::vector<NamedWall>& named_walls() {
  static const std::vector<NamedWall> walls{
      {.name = "flat-rough",
       .mapping = {{.key = "geometry", .word = "flat"}, {.key = "friction", .from = "contact.mu"}},
       .meaning = "table 2: a flat plane with the particles' own contact law, mu included"},
      {.name = "bumpy-smooth",
       .mapping = {{.key = "geometry", .word = "bumpy"},
                   {.key = "friction", .number = 0.0},
                   {.key = "diameter", .from = "bumpy.diameter"},
                   {.key = "spacing", .from = "bumpy.spacing"},
                   {.key = "lattice", .word = "hex"}},
       .meaning = "table 2: the bumpy block's hex layer of fixed spheres, normal force only"},
  };
  return walls;
}

int word_index(const WallKeyRule& rule, std::string_view word) {
  for (std::size_t i = 0; i < rule.words.size(); ++i)
    if (rule.words[i] == word) return static_cast<int>(i);
  return -1;
}

std::string words_text(const WallKeyRule& rule) {
  std::string out;
  for (const auto w : rule.words) out += (out.empty() ? "" : ", ") + std::string(w);
  return out;
}

bool in_range(const WallKeyRule& rule, double v) {
  if (rule.min && !(rule.min_open ? v > *rule.min : v >= *rule.min)) return false;
  if (rule.max && !(rule.max_open ? v < *rule.max : v <= *rule.max)) return false;
  return true;
}

namespace {}  // namespace

std::string range_text(const WallKeyRule& rule, const std::string& name) {
  std::string out;
  if (rule.min && rule.max) {
    out = shortest_text(*rule.min) + (rule.min_open ? " < " : " <= ") + name +
          (rule.max_open ? " < " : " <= ") + shortest_text(*rule.max);
  } else if (rule.min) {
    out = name + (rule.min_open ? " > " : " >= ") + shortest_text(*rule.min);
  } else if (rule.max) {
    out = name + (rule.max_open ? " < " : " <= ") + shortest_text(*rule.max);
  } else {
    out = "any number";
  }
  if (!rule.unit.empty()) out += " " + std::string(rule.unit);
  if (!rule.range_note.empty()) out += " (" + std::string(rule.range_note) + ")";
  return out;
}

// ---- enum names: the table's words ----------------------------------------------------------

namespace {
const char* word_of(std::string_view key, int index) {
  return wall_key(key).words.at(static_cast<std::size_t>(index)).data();  // literals: NUL-ended
}
}  // namespace

// named_walls() lists them in WallKind's order.
const char* to_string(WallKind kind) {
  return kind == WallKind::custom ? "custom"
                                  : named_walls().at(static_cast<std::size_t>(kind)).name.data();
}
const char* to_string(WallGeometry g) { return word_of("geometry", static_cast<int>(g)); }
const char* to_string(WallLattice l) { return word_of("lattice", static_cast<int>(l)); }
const char* to_string(LatticeRows r) { return word_of("rows", static_cast<int>(r)); }
const char* to_string(LatticeFit f) { return word_of("fit", static_cast<int>(f)); }

// ---- a wall as it acts --------------------------------------------------------------------

namespace {

// splitmix64 (Steele et al. 2014) of the seed and side: a stream of its own for each wall,
// unrelated to the particles' (std::mt19937_64 seeded with the run's seed itself).
unsigned long long layer_seed(unsigned long long seed, int side) {
  unsigned long long z = seed + 0x9e3779b97f4a7c15ULL * (2ULL + static_cast<unsigned>(side));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The value of an inherited key in this config.
double inherited(const Config& c, std::string_view key) {
  if (key == "contact.mu") return c.contact.mu;
  if (key == "bumpy.diameter") return c.bumpy.diameter;
  if (key == "bumpy.spacing") return c.bumpy.spacing;
  if (key == "particles.polydispersity") return c.particles.polydispersity;
  throw std::out_of_range("no inherited wall key " + std::string(key));
}

double named_number(const Config& c, const NamedWallValue& v) {
  return v.from.empty() ? v.number.value() : inherited(c, v.from);
}

}  // namespace

WallParams wall_params(const Config& c, int side) {
  const WallSpec& w = side == 0 ? c.walls.lo : c.walls.hi;
  WallParams out;
  if (w.kind != WallKind::custom) {
    // A named wall: its mapping from the table, the rest of the bumpy block as it is.
    out.bumpy = c.bumpy;
    for (const auto& v : named_walls().at(static_cast<std::size_t>(w.kind)).mapping) {
      if (v.key == "geometry")
        out.geometry = static_cast<WallGeometry>(word_index(wall_key("geometry"), v.word));
      if (v.key == "friction") out.friction = named_number(c, v);
      if (v.key == "diameter") out.bumpy.diameter = named_number(c, v);
      if (v.key == "spacing") out.bumpy.spacing = named_number(c, v);
      if (v.key == "lattice")
        out.bumpy.lattice = static_cast<WallLattice>(word_index(wall_key("lattice"), v.word));
    }
    if (out.geometry != WallGeometry::bumpy) out.bumpy = BumpySpec{};
    return out;
  }
  out.geometry = w.geometry;
  out.friction = w.friction;
  out.bumpy.diameter = w.diameter.value_or(c.bumpy.diameter);
  out.bumpy.spacing = w.spacing.value_or(c.bumpy.spacing);
  out.bumpy.lattice = w.lattice;
  out.bumpy.rows = w.rows;
  out.bumpy.fit = w.fit;
  out.bumpy.polydispersity = w.polydispersity.value_or(c.particles.polydispersity);
  out.bumpy.target_coverage = w.target_coverage;
  out.bumpy.seed = layer_seed(w.seed.value_or(c.seed), side);
  return out;
}

std::string wall_label(const Config& c, int side) {
  const WallSpec& w = side == 0 ? c.walls.lo : c.walls.hi;
  if (w.kind != WallKind::custom) return to_string(w.kind);
  const WallParams p = wall_params(c, side);
  char buf[160];
  if (p.geometry == WallGeometry::flat) {
    std::snprintf(buf, sizeof buf, "flat mu=%g", p.friction);
  } else if (p.bumpy.lattice == WallLattice::random) {
    std::snprintf(buf, sizeof buf, "bumpy random d_w=%g p=%g target_coverage=%g mu=%g%s",
                  p.bumpy.diameter, p.bumpy.polydispersity, p.bumpy.target_coverage, p.friction,
                  w.seed ? (" seed=" + std::to_string(*w.seed)).c_str() : "");
  } else {
    // rows and fit only where they differ from the defaults, so older labels stay as they were
    std::snprintf(buf, sizeof buf, "bumpy %s d_w=%g a=%g mu=%g%s%s", to_string(p.bumpy.lattice),
                  p.bumpy.diameter, p.bumpy.spacing, p.friction,
                  p.bumpy.rows == LatticeRows::y ? " rows=y" : "",
                  p.bumpy.fit != LatticeFit::stretch
                      ? (std::string(" fit=") + to_string(p.bumpy.fit)).c_str()
                      : "");
  }
  return buf;
}

std::string wall_class(const WallParams& p) {
  const std::string_view code = wall_class_code(to_string(p.geometry), p.friction);
  if (code.empty()) throw std::logic_error("wall classes do not cover every wall");
  return std::string(code);
}

// ---- JSON -----------------------------------------------------------------------------------

namespace {

using ojson = nlohmann::ordered_json;

ojson rule_json(const WallKeyRule& r) {
  ojson j;
  j["key"] = r.key;
  j["type"] = r.type == WallValue::word     ? "word"
              : r.type == WallValue::number ? "number"
                                            : "integer";
  if (r.type == WallValue::word) {
    j["values"] = ojson::array();
    for (const auto w : r.words) j["values"].push_back(w);
  }
  if (r.required) j["required"] = true;
  if (!r.default_word.empty()) j["default"] = r.default_word;
  if (r.default_number) {
    if (r.type == WallValue::integer)
      j["default"] = static_cast<unsigned long long>(*r.default_number);
    else
      j["default"] = *r.default_number;
  }
  if (!r.default_from.empty()) j["default_from"] = r.default_from;
  if (r.type != WallValue::word) {
    ojson range = ojson::object();
    if (r.min) range[r.min_open ? "exclusive_minimum" : "minimum"] = *r.min;
    if (r.max) range[r.max_open ? "exclusive_maximum" : "maximum"] = *r.max;
    j["range"] = range;
    j["range_text"] = range_text(r, std::string(r.key));
  }
  if (!r.geometry.empty()) j["geometry"] = r.geometry;
  if (!r.lattices.empty()) {
    j["lattices"] = ojson::array();
    for (const auto l : r.lattices) j["lattices"].push_back(l);
  }
  if (!r.unit.empty()) j["unit"] = r.unit;
  j["meaning"] = r.meaning;
  return j;
}

}  // namespace

std::string wall_grammar_json() {
  ojson j;
  j["format"] = "chutewave-wall-grammar/1";
  j["keys"] = ojson::array();
  for (const auto& r : wall_keys()) j["keys"].push_back(rule_json(r));
  j["inherited"] = ojson::array();
  for (const auto& r : wall_inherited_keys()) j["inherited"].push_back(rule_json(r));
  j["named"] = ojson::array();
  for (const auto& n : named_walls()) {
    ojson m = ojson::object();
    for (const auto& v : n.mapping) {
      if (!v.word.empty())
        m[std::string(v.key)] = v.word;
      else if (v.number)
        m[std::string(v.key)] = *v.number;
      else
        m[std::string(v.key)] = ojson{{"from", v.from}};
    }
    j["named"].push_back({{"name", n.name}, {"mapping", m}, {"meaning", n.meaning}});
  }
  j["classes"] = ojson::array();
  for (const auto& k : wall_classes()) {
    j["classes"].push_back(
        {{"code", k.code}, {"geometry", k.geometry}, {"rough", k.rough}, {"meaning", k.meaning}});
  }
  return j.dump(2) + "\n";
}

std::string wall_json(const Config& c, int side) {
  const WallSpec& w = side == 0 ? c.walls.lo : c.walls.hi;
  const WallParams p = wall_params(c, side);
  ojson params;
  params["geometry"] = to_string(p.geometry);
  params["friction"] = p.friction;
  if (p.geometry == WallGeometry::bumpy) {
    params["diameter"] = p.bumpy.diameter;
    const bool random = p.bumpy.lattice == WallLattice::random;
    if (!random) params["spacing"] = p.bumpy.spacing;
    params["lattice"] = to_string(p.bumpy.lattice);
    if (p.bumpy.lattice == WallLattice::hex) params["rows"] = to_string(p.bumpy.rows);
    if (!random) params["fit"] = to_string(p.bumpy.fit);
    if (random) {
      params["polydispersity"] = p.bumpy.polydispersity;
      params["target_coverage"] = p.bumpy.target_coverage;
      params["seed"] = w.kind == WallKind::custom ? w.seed.value_or(c.seed) : c.seed;
    }
  }
  ojson j;
  j["name"] = w.kind == WallKind::custom ? ojson(nullptr) : ojson(to_string(w.kind));
  j["params"] = params;
  j["label"] = wall_label(c, side);
  j["class"] = wall_class(p);
  return j.dump(2) + "\n";
}

}  // namespace chutewave
