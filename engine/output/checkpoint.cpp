// Checkpoint files: the full state of a run, so that a resumed run continues bit-for-bit.
#include <stdexcept>

#include "common/errors.hpp"
#include "output/files.hpp"

namespace chutewave {

namespace {

using Column = std::vector<double> Particles::*;

void write_vec3(hid_t g, const char* name, const Particles& p, Column a, Column b, Column c) {
  const std::size_t n = p.size();
  std::vector<double> v(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    v[3 * i] = (p.*a)[i];
    v[3 * i + 1] = (p.*b)[i];
    v[3 * i + 2] = (p.*c)[i];
  }
  h5::dataset_doubles(g, name, v.data(), n, 3);
}

void read_vec3(hid_t g, const char* name, const std::string& file, std::size_t n, Particles& p,
               Column a, Column b, Column c) {
  std::size_t rows = 0;
  const auto v = h5::read_doubles(g, name, file, 2, 3, &rows);
  if (rows != n)
    throw InputError("file " + file + ": /state/" + name + " has " + std::to_string(rows) +
                     " rows, /state/radius has " + std::to_string(n));
  (p.*a).resize(n);
  (p.*b).resize(n);
  (p.*c).resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    (p.*a)[i] = v[3 * i];
    (p.*b)[i] = v[3 * i + 1];
    (p.*c)[i] = v[3 * i + 2];
  }
}

void read_column(hid_t g, const char* name, const std::string& file, std::size_t n,
                 std::vector<double>& out) {
  std::size_t rows = 0;
  out = h5::read_doubles(g, name, file, 1, 0, &rows);
  if (rows != n)
    throw InputError("file " + file + ": /state/" + name + " has " + std::to_string(rows) +
                     " rows, /state/radius has " + std::to_string(n));
}

}  // namespace

void write_checkpoint(const std::string& path, const Checkpoint& cp) {
  h5::silence_errors();
  const Particles& p = cp.particles;
  const std::size_t n = p.size();
  for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy,
                        &p.fz, &p.tx, &p.ty, &p.tz, &p.mass, &p.inertia})
    if (v->size() != n)
      throw std::invalid_argument("write_checkpoint: particle arrays differ in length");
  const ProfileAccumulator& acc = cp.profiles;
  const auto nb = static_cast<std::size_t>(acc.bins);
  for (const auto* v : {&acc.phi_sum, &acc.mass_sum, &acc.momentum_y_sum, &acc.fluctuation_sum})
    if (v->size() != nb)
      throw std::invalid_argument("write_checkpoint: profile accumulator sums differ from bins");

  detail::write_atomically(path, [&](const std::string& tmp) {
    h5::Handle f = h5::create_file(tmp);
    detail::write_info(f, checkpoint_format, cp.info);
    h5::attr_uint64(f, "step", cp.step);
    h5::attr_double(f, "t", cp.t);
    h5::dataset_string(f, "config_yaml", cp.config_yaml);
    h5::dataset_string(f, "rng_state", cp.rng_state);
    {
      h5::Handle g = h5::create_group(f, "state");
      write_vec3(g, "position", p, &Particles::x, &Particles::y, &Particles::z);
      write_vec3(g, "velocity", p, &Particles::vx, &Particles::vy, &Particles::vz);
      write_vec3(g, "omega", p, &Particles::wx, &Particles::wy, &Particles::wz);
      write_vec3(g, "force", p, &Particles::fx, &Particles::fy, &Particles::fz);
      write_vec3(g, "torque", p, &Particles::tx, &Particles::ty, &Particles::tz);
      h5::dataset_doubles(g, "radius", p.radius.data(), n);
      h5::dataset_doubles(g, "mass", p.mass.data(), n);
      h5::dataset_doubles(g, "inertia", p.inertia.data(), n);
    }
    detail::fault_point("checkpoint:state");
    {
      h5::Handle g = h5::create_group(f, "history");
      const std::size_t h = cp.history.size();
      std::vector<std::int64_t> i(h), j(h);
      std::vector<double> xi(3 * h);
      for (std::size_t k = 0; k < h; ++k) {
        i[k] = cp.history[k].i;
        j[k] = cp.history[k].j;
        for (int c = 0; c < 3; ++c) xi[3 * k + c] = cp.history[k].xi[c];
      }
      h5::dataset_int64(g, "i", i.data(), h);
      h5::dataset_int64(g, "j", j.data(), h);
      h5::dataset_doubles(g, "xi", xi.data(), h, 3);
    }
    {
      h5::Handle g = h5::create_group(f, "profile_accumulator");
      h5::attr_doubles(g, "box", std::array<double, 3>{acc.box.lx, acc.box.ly, acc.box.lz}.data(),
                       3);
      h5::attr_int64(g, "bins", acc.bins);
      h5::attr_int64(g, "samples", acc.samples);
      h5::dataset_doubles(g, "phi_sum", acc.phi_sum.data(), nb);
      h5::dataset_doubles(g, "mass_sum", acc.mass_sum.data(), nb);
      h5::dataset_doubles(g, "momentum_y_sum", acc.momentum_y_sum.data(), nb);
      h5::dataset_doubles(g, "fluctuation_sum", acc.fluctuation_sum.data(), nb);
    }
    detail::fault_point("checkpoint:record");
    detail::write_record(f, cp.record);
    if (f.close() < 0) throw std::runtime_error("HDF5: closing " + tmp + " failed");
    detail::fault_point("checkpoint:before-rename");
  });
}

Checkpoint read_checkpoint(const std::string& path) {
  h5::Handle f = h5::open_file(path);
  if (detail::check_format(f, path) != checkpoint_format)
    throw InputError("file " + path + ": is a run file, not a checkpoint (format " +
                     checkpoint_format + " expected)");
  Checkpoint cp;
  detail::read_info(f, path, cp.info);
  cp.step = h5::read_attr_uint64(f, "step", path);
  cp.t = h5::read_attr_double(f, "t", path);
  cp.config_yaml = h5::read_string_dataset(f, "config_yaml", path);
  cp.rng_state = h5::read_string_dataset(f, "rng_state", path);
  {
    h5::Handle g = h5::open_group(f, "state", path);
    Particles& p = cp.particles;
    std::size_t n = 0;
    p.radius = h5::read_doubles(g, "radius", path, 1, 0, &n);
    read_vec3(g, "position", path, n, p, &Particles::x, &Particles::y, &Particles::z);
    read_vec3(g, "velocity", path, n, p, &Particles::vx, &Particles::vy, &Particles::vz);
    read_vec3(g, "omega", path, n, p, &Particles::wx, &Particles::wy, &Particles::wz);
    read_vec3(g, "force", path, n, p, &Particles::fx, &Particles::fy, &Particles::fz);
    read_vec3(g, "torque", path, n, p, &Particles::tx, &Particles::ty, &Particles::tz);
    read_column(g, "mass", path, n, p.mass);
    read_column(g, "inertia", path, n, p.inertia);
  }
  {
    h5::Handle g = h5::open_group(f, "history", path);
    const auto i = h5::read_int64(g, "i", path), j = h5::read_int64(g, "j", path);
    std::size_t rows = 0;
    const auto xi = h5::read_doubles(g, "xi", path, 2, 3, &rows);
    if (j.size() != i.size() || rows != i.size())
      throw InputError("file " + path + ": /history/i, j and xi differ in length");
    cp.history.resize(i.size());
    for (std::size_t k = 0; k < i.size(); ++k) {
      cp.history[k].i = i[k];
      cp.history[k].j = j[k];
      for (int c = 0; c < 3; ++c) cp.history[k].xi[c] = xi[3 * k + c];
    }
  }
  {
    h5::Handle g = h5::open_group(f, "profile_accumulator", path);
    ProfileAccumulator& acc = cp.profiles;
    const auto box = h5::read_attr_doubles(g, "box", path);
    if (box.size() != 3) throw InputError("file " + path + ": /profile_accumulator box needs 3");
    acc.box = Box{box[0], box[1], box[2]};
    acc.bins = static_cast<int>(h5::read_attr_int64(g, "bins", path));
    acc.samples = h5::read_attr_int64(g, "samples", path);
    const auto nb = static_cast<std::size_t>(acc.bins);
    const auto sums = [&](const char* name, std::vector<double>& out) {
      out = h5::read_doubles(g, name, path, 1, 0);
      if (out.size() != nb)
        throw InputError("file " + path + ": /profile_accumulator/" + name + " should have " +
                         std::to_string(nb) + " bins");
    };
    sums("phi_sum", acc.phi_sum);
    sums("mass_sum", acc.mass_sum);
    sums("momentum_y_sum", acc.momentum_y_sum);
    sums("fluctuation_sum", acc.fluctuation_sum);
  }
  detail::read_record(f, path, cp.record);
  return cp;
}

}  // namespace chutewave
