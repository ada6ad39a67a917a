// run.h5 and run.xdmf (docs/design.md §3): writing, reading back, and the last snapshot as
// particles.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <variant>

#include "chutewave_version.hpp"
#include "common/errors.hpp"
#include "common/utc_time.hpp"
#include "output/files.hpp"

namespace chutewave {

std::function<void(std::string_view)> output_testing::fault_hook;

std::string engine_git_commit() {
  return std::string(build::git_commit) + (build::git_dirty ? "-dirty" : "");
}

namespace detail {

namespace fs = std::filesystem;

void fault_point(std::string_view stage) {
  if (output_testing::fault_hook) output_testing::fault_hook(stage);
  // Pauses requested by the robustness tests, so that a SIGKILL lands in a half-written file.
  const char* var = stage == "checkpoint:record" ? "CHUTEWAVE_TEST_CHECKPOINT_PAUSE"
                    : stage == "run:datasets"    ? "CHUTEWAVE_TEST_RUN_FILE_PAUSE"
                                                 : nullptr;
  if (const char* s = var ? std::getenv(var) : nullptr) {
    const double seconds = std::strtod(s, nullptr);
    if (seconds > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  }
}

namespace {

void fsync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_DIRECTORY : 0) | O_RDONLY);
  if (fd < 0) {
    if (directory) return;  // best effort: some file systems refuse to open directories
    throw std::runtime_error("cannot reopen " + path + " to sync it: " + std::strerror(errno));
  }
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0 && !directory)
    throw std::runtime_error("fsync of " + path + " failed: " + std::strerror(errno));
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  fs::remove(tmp, ec);  // a stale temporary from a writer that was killed
  try {
    write(tmp);
    fsync_path(tmp, false);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + why);
  }
  const fs::path parent = fs::path(path).parent_path();
  fsync_path(parent.empty() ? "." : parent.string(), true);
}

void write_info(hid_t root, const char* format, const RunInfo& info) {
  h5::attr_string(root, "format", format);
  h5::attr_string(root, "engine_version",
                  info.engine_version.empty() ? build::version : info.engine_version);
  h5::attr_string(root, "git_commit",
                  info.git_commit.empty() ? engine_git_commit() : info.git_commit);
  h5::attr_string(root, "created", info.created.empty() ? utc_now_iso8601() : info.created);
  h5::attr_string(root, "host", info.host.empty() ? host_name() : info.host);
  h5::attr_int64(root, "threads", info.threads);
  h5::attr_string(root, "config_yaml", info.config_yaml);
  h5::attr_string(root, "config_sha256", sha256_hex(info.config_yaml));
  h5::attr_uint64(root, "seed", info.seed);
  h5::attr_int64(root, "n_particles", info.n_particles);
  h5::attr_double(root, "phi_actual", info.phi_actual);
  h5::attr_double(root, "dt", info.dt);
  h5::attr_string(root, "wall_lo", info.wall_lo);
  h5::attr_string(root, "wall_hi", info.wall_hi);
  if (!info.wall_lo_params.empty()) h5::attr_string(root, "wall_lo_params", info.wall_lo_params);
  if (!info.wall_hi_params.empty()) h5::attr_string(root, "wall_hi_params", info.wall_hi_params);
  h5::attr_doubles(root, "box", info.box.data(), 3);
  h5::attr_double(root, "d", info.d);
  h5::attr_double(root, "g", info.g);
  h5::attr_doubles(root, "gravity", info.gravity.data(), 3);
  h5::attr_doubles(root, "bumpy_spacing", info.bumpy_spacing.data(), 2);
  if (!info.wall_spheres[0].empty() || !info.wall_spheres[1].empty()) {
    h5::Handle g = h5::create_group(root, "walls");
    for (std::size_t s = 0; s < 2; ++s)
      if (const std::vector<double>& w = info.wall_spheres[s]; !w.empty())
        h5::dataset_doubles(g, s == 0 ? "lo_spheres" : "hi_spheres", w.data(), w.size() / 4, 4);
  }
  h5::attr_string(root, "compiler", build::compiler);
  h5::attr_string(root, "compiler_flags", build::flags);
  h5::attr_string(root, "started", info.started);
  h5::attr_string(root, "finished", info.finished);
  h5::attr_double(root, "wall_time_s", info.wall_time_s);
  if (!info.settle.empty()) h5::attr_string(root, "settle", info.settle);
  if (!info.initial_state.empty()) {
    h5::attr_string(root, "initial_file", info.initial_file);
    h5::attr_string(root, "initial_sha256", info.initial_sha256);
    if (info.initial_time) h5::attr_double(root, "initial_time", *info.initial_time);
    h5::attr_string(root, "initial_state", info.initial_state);
  }
}

std::string check_format(hid_t root, const std::string& file) {
  if (!h5::has_attr(root, "format"))
    throw InputError("file " + file + ": no 'format' attribute; expected a chutewave file (" +
                     run_format + " or " + checkpoint_format + ")");
  const std::string format = h5::read_attr_string(root, "format", file);
  if (format != run_format && format != checkpoint_format)
    throw InputError("file " + file + ": format is '" + format + "'; expected " + run_format +
                     " or " + checkpoint_format);
  return format;
}

void read_info(hid_t root, const std::string& file, RunInfo& info) {
  info.engine_version = h5::read_attr_string(root, "engine_version", file);
  info.git_commit = h5::read_attr_string(root, "git_commit", file);
  info.created = h5::read_attr_string(root, "created", file);
  info.host = h5::read_attr_string(root, "host", file);
  info.threads = static_cast<int>(h5::read_attr_int64(root, "threads", file));
  info.config_yaml = h5::read_attr_string(root, "config_yaml", file);
  if (h5::read_attr_string(root, "config_sha256", file) != sha256_hex(info.config_yaml))
    throw InputError("file " + file + ": config_sha256 does not match config_yaml (damaged?)");
  info.seed = h5::read_attr_uint64(root, "seed", file);
  info.n_particles = h5::read_attr_int64(root, "n_particles", file);
  info.phi_actual = h5::read_attr_double(root, "phi_actual", file);
  info.dt = h5::read_attr_double(root, "dt", file);
  info.wall_lo = h5::read_attr_string(root, "wall_lo", file);
  info.wall_hi = h5::read_attr_string(root, "wall_hi", file);
  for (auto [name, dst] : {std::pair{"wall_lo_params", &info.wall_lo_params},
                           std::pair{"wall_hi_params", &info.wall_hi_params}}) {
    if (h5::has_attr(root, name)) *dst = h5::read_attr_string(root, name, file);
  }
  const auto copy = [&](const char* name, double* out, std::size_t n) {
    const auto v = h5::read_attr_doubles(root, name, file);
    if (v.size() != n)
      throw InputError("file " + file + ": attribute '" + name + "' should hold " +
                       std::to_string(n) + " numbers");
    std::copy(v.begin(), v.end(), out);
  };
  copy("box", info.box.data(), 3);
  info.d = h5::read_attr_double(root, "d", file);
  info.g = h5::read_attr_double(root, "g", file);
  copy("gravity", info.gravity.data(), 3);
  copy("bumpy_spacing", info.bumpy_spacing.data(), 2);
  info.started = h5::read_attr_string(root, "started", file);
  info.finished = h5::read_attr_string(root, "finished", file);
  info.wall_time_s = h5::read_attr_double(root, "wall_time_s", file);
  if (h5::has_attr(root, "settle")) info.settle = h5::read_attr_string(root, "settle", file);
  // Only in runs started from a file (and in their checkpoints, so that a resumed run keeps it).
  if (h5::has_attr(root, "initial_state")) {
    info.initial_state = h5::read_attr_string(root, "initial_state", file);
    info.initial_file = h5::read_attr_string(root, "initial_file", file);
    info.initial_sha256 = h5::read_attr_string(root, "initial_sha256", file);
    if (h5::has_attr(root, "initial_time"))
      info.initial_time = h5::read_attr_double(root, "initial_time", file);
  }
}

namespace {

// The /series datasets in the order they are written, one per SeriesRow member: the one list
// that the writer and the reader (and so checkpoints) both go through.
using SeriesMember = std::variant<double SeriesRow::*, std::array<double, 3> SeriesRow::*,
                                  std::int64_t SeriesRow::*>;
struct SeriesField {
  const char* name;
  SeriesMember member;
};
constexpr auto series_fields = std::to_array<SeriesField>({
    {"t", &SeriesRow::t},
    {"com", &SeriesRow::com},
    {"vel", &SeriesRow::vel},
    {"ke", &SeriesRow::ke},
    {"temperature", &SeriesRow::temperature},
    {"temperature_lo", &SeriesRow::temperature_lo},
    {"temperature_hi", &SeriesRow::temperature_hi},
    {"wall_force_lo", &SeriesRow::wall_force_lo},
    {"wall_force_hi", &SeriesRow::wall_force_hi},
    {"contacts", &SeriesRow::contacts},
    {"max_overlap", &SeriesRow::max_overlap},
});

// /series/<name>: [S] doubles, [S, 3] doubles or [S] int64, by the member's type.
void write_series_column(hid_t g, const char* name, const std::vector<SeriesRow>& rows,
                         double SeriesRow::*member) {
  std::vector<double> col(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) col[i] = rows[i].*member;
  h5::dataset_doubles(g, name, col.data(), rows.size());
}
void write_series_column(hid_t g, const char* name, const std::vector<SeriesRow>& rows,
                         std::array<double, 3> SeriesRow::*member) {
  std::vector<double> col(3 * rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int k = 0; k < 3; ++k) col[3 * i + k] = (rows[i].*member)[k];
  h5::dataset_doubles(g, name, col.data(), rows.size(), 3);
}
void write_series_column(hid_t g, const char* name, const std::vector<SeriesRow>& rows,
                         std::int64_t SeriesRow::*member) {
  std::vector<std::int64_t> col(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) col[i] = rows[i].*member;
  h5::dataset_int64(g, name, col.data(), rows.size());
}

void check_series_rows(const char* name, const std::string& file, std::size_t rows, std::size_t s) {
  if (rows != s)
    throw InputError("file " + file + ": /series/" + name + " has " + std::to_string(rows) +
                     " rows, /series/t has " + std::to_string(s));
}

// Reads /series/<name> into that member of every row (rows is already /series/t's length).
void read_series_column(hid_t g, const char* name, const std::string& file,
                        std::vector<SeriesRow>& rows, double SeriesRow::*member) {
  std::size_t n = 0;
  const auto v = h5::read_doubles(g, name, file, 1, 0, &n);
  check_series_rows(name, file, n, rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].*member = v[i];
}
void read_series_column(hid_t g, const char* name, const std::string& file,
                        std::vector<SeriesRow>& rows, std::array<double, 3> SeriesRow::*member) {
  std::size_t n = 0;
  const auto v = h5::read_doubles(g, name, file, 2, 3, &n);
  check_series_rows(name, file, n, rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int k = 0; k < 3; ++k) (rows[i].*member)[k] = v[3 * i + k];
}
void read_series_column(hid_t g, const char* name, const std::string& file,
                        std::vector<SeriesRow>& rows, std::int64_t SeriesRow::*member) {
  const auto v = h5::read_int64(g, name, file);
  check_series_rows(name, file, v.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].*member = v[i];
}

// /<name>/: z_edges [B+1], t [P], phi, vy, temperature [P,B] (/profiles and /profiles_window).
void write_profiles(hid_t root, const char* name, const std::vector<double>& z_edges,
                    const std::vector<ProfileWindow>& windows) {
  h5::Handle g = h5::create_group(root, name);
  const std::size_t bins = z_edges.empty() ? 0 : z_edges.size() - 1;
  h5::dataset_doubles(g, "z_edges", z_edges.data(), z_edges.size());
  const std::size_t p = windows.size();
  std::vector<double> t(p), phi(p * bins), vy(p * bins), temp(p * bins);
  for (std::size_t w = 0; w < p; ++w) {
    const ProfileWindow& win = windows[w];
    if (win.phi.size() != bins || win.vy.size() != bins || win.temperature.size() != bins)
      throw std::invalid_argument(std::string(name) + " window " + std::to_string(w) + " has " +
                                  std::to_string(win.phi.size()) + " bins, z_edges implies " +
                                  std::to_string(bins));
    t[w] = win.t;
    std::copy(win.phi.begin(), win.phi.end(), phi.begin() + static_cast<long>(w * bins));
    std::copy(win.vy.begin(), win.vy.end(), vy.begin() + static_cast<long>(w * bins));
    std::copy(win.temperature.begin(), win.temperature.end(),
              temp.begin() + static_cast<long>(w * bins));
  }
  h5::dataset_doubles(g, "t", t.data(), p);
  h5::dataset_doubles(g, "phi", phi.data(), p, bins);
  h5::dataset_doubles(g, "vy", vy.data(), p, bins);
  h5::dataset_doubles(g, "temperature", temp.data(), p, bins);
}

// The windows of /<name>/, and its z_edges into *z_edges.
std::vector<ProfileWindow> read_profiles(hid_t root, const char* name, const std::string& file,
                                         std::vector<double>& z_edges) {
  h5::Handle g = h5::open_group(root, name, file);
  z_edges = h5::read_doubles(g, "z_edges", file, 1, 0);
  const std::size_t bins = z_edges.empty() ? 0 : z_edges.size() - 1;
  std::size_t p = 0;
  const auto t = h5::read_doubles(g, "t", file, 1, 0, &p);
  const auto matrix = [&](const char* m) {
    std::size_t rows = 0;
    auto v = h5::read_doubles(g, m, file, 2, 0, &rows);
    if (rows != p || v.size() != p * bins)
      throw InputError("file " + file + ": /" + name + "/" + m + " should be [" +
                       std::to_string(p) + ", " + std::to_string(bins) + "]");
    return v;
  };
  const auto phi = matrix("phi"), vy = matrix("vy"), temp = matrix("temperature");
  std::vector<ProfileWindow> out(p);
  for (std::size_t w = 0; w < p; ++w) {
    ProfileWindow& win = out[w];
    win.t = t[w];
    const auto b = phi.begin() + static_cast<long>(w * bins);
    win.phi.assign(b, b + static_cast<long>(bins));
    const auto bv = vy.begin() + static_cast<long>(w * bins);
    win.vy.assign(bv, bv + static_cast<long>(bins));
    const auto bt = temp.begin() + static_cast<long>(w * bins);
    win.temperature.assign(bt, bt + static_cast<long>(bins));
  }
  return out;
}

}  // namespace

void write_record(hid_t root, const RunRecord& rec) {
  {
    h5::Handle g = h5::create_group(root, "series");
    for (const SeriesField& f : series_fields)
      std::visit([&](auto member) { write_series_column(g, f.name, rec.series, member); },
                 f.member);
  }
  write_profiles(root, "profiles", rec.z_edges, rec.profiles);
  // only with output.profile_window, so that a run without it writes the file it always did
  if (!rec.window_profiles.empty())
    write_profiles(root, "profiles_window", rec.z_edges, rec.window_profiles);
  {
    h5::Handle g = h5::create_group(root, "snapshots");
    for (std::size_t k = 0; k < rec.snapshots.size(); ++k) {
      const Snapshot& snap = rec.snapshots[k];
      const std::size_t n = snap.radius.size();
      if (snap.position.size() != 3 * n || snap.velocity.size() != 3 * n ||
          snap.omega.size() != 3 * n)
        throw std::invalid_argument("snapshot " + std::to_string(k) + " has inconsistent sizes");
      h5::Handle sg = h5::create_group(g, std::to_string(k));
      h5::attr_double(sg, "t", snap.t);
      h5::dataset_doubles(sg, "position", snap.position.data(), n, 3);
      h5::dataset_doubles(sg, "velocity", snap.velocity.data(), n, 3);
      h5::dataset_doubles(sg, "omega", snap.omega.data(), n, 3);
      h5::dataset_doubles(sg, "radius", snap.radius.data(), n);
    }
  }
}

void read_record(hid_t root, const std::string& file, RunRecord& rec) {
  rec = RunRecord{};
  {
    h5::Handle g = h5::open_group(root, "series", file);
    std::size_t s = 0;
    h5::read_doubles(g, "t", file, 1, 0, &s);  // /series/t sets the row count every column has
    rec.series.resize(s);
    for (const SeriesField& f : series_fields)
      std::visit([&](auto member) { read_series_column(g, f.name, file, rec.series, member); },
                 f.member);
  }
  rec.profiles = read_profiles(root, "profiles", file, rec.z_edges);
  if (H5Lexists(root, "profiles_window", H5P_DEFAULT) > 0) {
    std::vector<double> edges;
    rec.window_profiles = read_profiles(root, "profiles_window", file, edges);
    if (edges != rec.z_edges)
      throw InputError("file " + file + ": /profiles_window/z_edges differ from /profiles/z_edges");
  }
  {
    h5::Handle g = h5::open_group(root, "snapshots", file);
    const auto names = h5::member_names(g);
    rec.snapshots.resize(names.size());
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string name = std::to_string(k);  // groups are 0 .. K-1 (stored by name order)
      h5::Handle sg = h5::open_group(g, name, file);
      Snapshot& snap = rec.snapshots[k];
      snap.t = h5::read_attr_double(sg, "t", file);
      std::size_t n = 0;
      snap.radius = h5::read_doubles(sg, "radius", file, 1, 0, &n);
      const auto vec = [&](const char* what) {
        std::size_t rows = 0;
        auto v = h5::read_doubles(sg, what, file, 2, 3, &rows);
        if (rows != n)
          throw InputError("file " + file + ": /snapshots/" + name + "/" + what + " has " +
                           std::to_string(rows) + " rows, radius has " + std::to_string(n));
        return v;
      };
      snap.position = vec("position");
      snap.velocity = vec("velocity");
      snap.omega = vec("omega");
    }
  }
}

}  // namespace detail

namespace {

// Particle count shared by every snapshot (0 if there are none or they differ): the run file
// then holds one explicit vertex list /xdmf/vertices [N,1] = 0..N-1 that every grid's
// Polyvertex topology references (readers differ on implicit connectivity; explicit always works).
std::size_t shared_snapshot_size(const RunRecord& record) {
  if (record.snapshots.empty()) return 0;
  const std::size_t n = record.snapshots.front().radius.size();
  for (const Snapshot& s : record.snapshots)
    if (s.radius.size() != n) return 0;
  return n;
}

}  // namespace

std::string xdmf_text(const std::string& h5_name, const RunRecord& record) {
  const std::size_t shared_n = shared_snapshot_size(record);
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\" ?>\n"
    << "<!-- Snapshots of " << h5_name
    << " as point clouds (docs/design.md §3); open in ParaView. -->\n"
    << "<Xdmf Version=\"3.0\">\n  <Domain>\n"
    << "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < record.snapshots.size(); ++k) {
    const Snapshot& s = record.snapshots[k];
    const std::size_t n = s.radius.size();
    const std::string base = h5_name + ":/snapshots/" + std::to_string(k) + "/";
    const auto item = [&](const std::string& dims, const char* dataset) {
      return "<DataItem Dimensions=\"" + dims +
             "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + base + dataset +
             "</DataItem>";
    };
    const std::string n3 = std::to_string(n) + " 3";
    x << "      <Grid Name=\"snapshot_" << k << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << s.t << "\"/>\n"
      << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
      << "\" NodesPerElement=\"1\"";
    if (shared_n > 0)
      x << ">\n          <DataItem Dimensions=\"" << n
        << " 1\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << h5_name
        << ":/xdmf/vertices</DataItem>\n        </Topology>\n";
    else
      x << "/>\n";
    x << "        <Geometry GeometryType=\"XYZ\">\n          " << item(n3, "position")
      << "\n        </Geometry>\n"
      << "        <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n          "
      << item(std::to_string(n), "radius") << "\n        </Attribute>\n"
      << "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n         "
         " "
      << item(n3, "velocity") << "\n        </Attribute>\n"
      << "        <Attribute Name=\"omega\" AttributeType=\"Vector\" Center=\"Node\">\n          "
      << item(n3, "omega") << "\n        </Attribute>\n"
      << "      </Grid>\n";
  }
  x << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return x.str();
}

void write_run_file(const std::string& path, const RunInfo& info, const RunRecord& record) {
  h5::silence_errors();
  detail::write_atomically(path, [&](const std::string& tmp) {
    h5::Handle f = h5::create_file(tmp);
    detail::write_info(f, run_format, info);
    detail::fault_point("run:datasets");
    detail::write_record(f, record);
    if (const std::size_t n = shared_snapshot_size(record); n > 0) {
      h5::Handle g = h5::create_group(f, "xdmf");
      std::vector<std::int64_t> ids(n);
      for (std::size_t i = 0; i < n; ++i) ids[i] = static_cast<std::int64_t>(i);
      h5::dataset_int64(g, "vertices", ids.data(), n, 1);
    }
    if (f.close() < 0) throw std::runtime_error("HDF5: closing " + tmp + " failed");
  });
  // The .xdmf names the .h5 by its file name only, so the pair can be moved together.
  const std::filesystem::path p(path);
  std::filesystem::path xdmf = p;
  xdmf.replace_extension(".xdmf");
  const std::string text = xdmf_text(p.filename().string(), record);
  detail::write_atomically(xdmf.string(), [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw InputError("cannot write " + tmp + ": check the directory is writable");
  });
}

void read_run_file(const std::string& path, RunInfo& info, RunRecord& record) {
  h5::Handle f = h5::open_file(path);
  detail::check_format(f, path);
  detail::read_info(f, path, info);
  detail::read_record(f, path, record);
}

Particles read_last_snapshot(const std::string& h5_path, double density) {
  return read_stored_state(h5_path, density).particles;
}

StoredState read_stored_state(const std::string& h5_path, double density) {
  h5::Handle f = h5::open_file(h5_path);
  const std::string format = detail::check_format(f, h5_path);
  StoredState out;
  out.checkpoint = format == checkpoint_format;
  detail::read_info(f, h5_path, out.info);
  std::vector<double> pos, vel, omega, radius;
  std::size_t n = 0;
  if (format == checkpoint_format) {
    out.t = h5::read_attr_double(f, "t", h5_path);
    {
      h5::Handle g = h5::open_group(f, "history", h5_path);
      const auto i = h5::read_int64(g, "i", h5_path), j = h5::read_int64(g, "j", h5_path);
      std::size_t rows = 0;
      const auto xi = h5::read_doubles(g, "xi", h5_path, 2, 3, &rows);
      if (j.size() != i.size() || rows != i.size())
        throw InputError("file " + h5_path + ": /history/i, j and xi differ in length");
      out.history.resize(i.size());
      for (std::size_t k = 0; k < i.size(); ++k) {
        out.history[k].i = i[k];
        out.history[k].j = j[k];
        for (int c = 0; c < 3; ++c) out.history[k].xi[c] = xi[3 * k + c];
      }
    }
    h5::Handle g = h5::open_group(f, "state", h5_path);
    radius = h5::read_doubles(g, "radius", h5_path, 1, 0, &n);
    pos = h5::read_doubles(g, "position", h5_path, 2, 3);
    vel = h5::read_doubles(g, "velocity", h5_path, 2, 3);
    omega = h5::read_doubles(g, "omega", h5_path, 2, 3);
  } else {
    h5::Handle g = h5::open_group(f, "snapshots", h5_path);
    const auto names = h5::member_names(g);
    if (names.empty()) throw InputError("file " + h5_path + ": has no /snapshots to start from");
    std::string last;
    double t_last = -INFINITY;
    for (const auto& name : names) {
      h5::Handle sg = h5::open_group(g, name, h5_path);
      const double t = h5::read_attr_double(sg, "t", h5_path);
      if (t >= t_last) t_last = t, last = name;
    }
    out.t = t_last;
    h5::Handle sg = h5::open_group(g, last, h5_path);
    radius = h5::read_doubles(sg, "radius", h5_path, 1, 0, &n);
    pos = h5::read_doubles(sg, "position", h5_path, 2, 3);
    vel = h5::read_doubles(sg, "velocity", h5_path, 2, 3);
    omega = h5::read_doubles(sg, "omega", h5_path, 2, 3);
  }
  if (pos.size() != 3 * n || vel.size() != 3 * n || omega.size() != 3 * n)
    throw InputError("file " + h5_path + ": position/velocity/omega do not match radius in size");
  if (n == 0) throw InputError("file " + h5_path + ": the state holds no particles");
  Particles p;
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz,
                  &p.tx, &p.ty, &p.tz, &p.radius, &p.mass, &p.inertia})
    v->assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = pos[3 * i], p.y[i] = pos[3 * i + 1], p.z[i] = pos[3 * i + 2];
    p.vx[i] = vel[3 * i], p.vy[i] = vel[3 * i + 1], p.vz[i] = vel[3 * i + 2];
    p.wx[i] = omega[3 * i], p.wy[i] = omega[3 * i + 1], p.wz[i] = omega[3 * i + 2];
    const double r = radius[i];
    if (!(r > 0.0) || !std::isfinite(r))
      throw InputError("file " + h5_path + ": particle " + std::to_string(i) + " has radius " +
                       std::to_string(r) + "; radii must be positive");
    p.radius[i] = r;
    // Sphere mass and moment of inertia 2/5 m r^2 (docs/design.md §2).
    p.mass[i] = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    p.inertia[i] = 0.4 * p.mass[i] * r * r;
  }
  for (const ContactHistoryEntry& e : out.history)
    if (e.i < 0 || static_cast<std::size_t>(e.i) >= n || e.j >= static_cast<std::int64_t>(n))
      throw InputError("file " + h5_path + ": /history names particle " + std::to_string(e.i) +
                       " or " + std::to_string(e.j) + " of " + std::to_string(n));
  out.particles = std::move(p);
  return out;
}

}  // namespace chutewave
