#include "analysis/series_input.hpp"

#include <hdf5.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "analysis/h5io.hpp"
#include "common/errors.hpp"
#include "common/number_text.hpp"

namespace chutewave::analysis {

namespace {

// As run files (run_series.cpp): the spacing may jitter by 1 % from rounding of step times.
constexpr double sampling_tolerance = 0.01;

void check_finite(const std::vector<double>& v, const std::string& where) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw InputError(where + ": " + (std::isnan(v[i]) ? "NaN" : "infinity") + " at sample " +
                       std::to_string(i));
}

// The uniform spacing of t, or InputError naming `where`.
double uniform_spacing(const std::vector<double>& t, const std::string& where) {
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double step = t[i] - t[i - 1];
    if (!(step > 0.0))
      throw InputError(where + ": times not strictly increasing at sample " + std::to_string(i));
    if (std::abs(step - dt) > sampling_tolerance * dt)
      throw InputError(where + ": times not uniformly sampled at sample " + std::to_string(i) +
                       " (step " + shortest_text(step) + " s, mean step " + shortest_text(dt) +
                       " s)");
  }
  return dt;
}

// Rows of `data` (dims from HDF5) as one series: the dataset itself if 1-D, or one column.
std::vector<double> one_column(const std::vector<double>& data, const std::vector<hsize_t>& dims,
                               std::optional<std::size_t> component, const std::string& where) {
  if (dims.size() == 1) {
    if (component && *component != 0)
      throw InputError(where + ": one-dimensional, has no component " + std::to_string(*component));
    return data;
  }
  if (dims.size() != 2)
    throw InputError(where + ": has " + std::to_string(dims.size()) +
                     " dimensions; need 1, or 2 with a component");
  if (!component)
    throw InputError(where + ": has " + std::to_string(dims[1]) +
                     " columns; name one as DATASET:COMPONENT (0-based)");
  if (*component >= dims[1])
    throw InputError(where + ": component " + std::to_string(*component) + " out of range (" +
                     std::to_string(dims[1]) + " columns)");
  std::vector<double> out(dims[0]);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = data[i * dims[1] + *component];
  return out;
}

SeriesInput read_hdf5(const std::string& path, const SeriesRequest& r) {
  if (r.key.empty())
    throw InputError(path + ": an HDF5 file needs --key DATASET[:COMPONENT] (e.g. /series/vel:1)");
  h5::Handle file = h5::open_read(path);
  const std::string where = path + ":" + r.key;
  if (!h5::has_object(file.get(), r.key)) throw InputError(where + ": no such dataset");
  std::vector<hsize_t> dims;
  SeriesInput s;
  s.source = where;
  if (r.component) s.source.append(":").append(std::to_string(*r.component));
  s.x = one_column(h5::read_doubles(file.get(), r.key, path, dims), dims, r.component, where);
  check_finite(s.x, s.source);
  const std::string time_key = !r.time_key.empty()                      ? r.time_key
                               : h5::has_object(file.get(), "series/t") ? "/series/t"
                                                                        : "";
  if (!r.dt && !time_key.empty()) {
    const std::string twhere = path + ":" + time_key;
    if (!h5::has_object(file.get(), time_key)) throw InputError(twhere + ": no such dataset");
    const std::vector<double> t =
        one_column(h5::read_doubles(file.get(), time_key, path, dims), dims, std::nullopt, twhere);
    if (t.size() == s.x.size() && t.size() >= 2) {
      check_finite(t, twhere);
      s.dt = uniform_spacing(t, twhere);
      s.t0 = t.front();
    } else if (!r.time_key.empty()) {
      throw InputError(twhere + ": " + std::to_string(t.size()) + " times for " +
                       std::to_string(s.x.size()) + " samples of " + s.source);
    }
  }
  return s;
}

// Splits a line at commas and white space.
std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : line) {
    if (c == ',' || c == ' ' || c == '\t' || c == '\r') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool parse_number(const std::string& f, double& v) {
  const char* end = f.data() + f.size();
  const auto r = std::from_chars(f.data(), end, v);
  return r.ec == std::errc() && r.ptr == end;
}

// The index of column `name` (a 0-based index or a header name) among `header`.
std::size_t column_index(const std::string& name, const std::vector<std::string>& header,
                         std::size_t columns, const std::string& path) {
  for (std::size_t j = 0; j < header.size(); ++j)
    if (header[j] == name) return j;
  std::size_t j = 0;
  const auto r = std::from_chars(name.data(), name.data() + name.size(), j);
  if (r.ec != std::errc() || r.ptr != name.data() + name.size())
    throw InputError(path + ": no column named '" + name + "'" +
                     (header.empty() ? " (the file has no header line)" : ""));
  if (j >= columns)
    throw InputError(path + ": column " + name + " out of range (" + std::to_string(columns) +
                     " columns)");
  return j;
}

SeriesInput read_text(const std::string& path, const SeriesRequest& r) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": file not found or unreadable");
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::string line;
  for (std::size_t no = 1; std::getline(in, line); ++no) {
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    const std::vector<std::string> f = fields_of(line);
    if (f.empty()) continue;
    std::vector<double> row(f.size());
    bool numeric = true;
    for (std::size_t j = 0; j < f.size() && numeric; ++j) numeric = parse_number(f[j], row[j]);
    if (!numeric && rows.empty() && header.empty()) {
      header = f;
      continue;
    }
    for (std::size_t j = 0; j < f.size(); ++j) {
      if (!parse_number(f[j], row[j]))
        throw InputError(path + ": line " + std::to_string(no) + ", field " +
                         std::to_string(j + 1) + ": '" + f[j] + "' is not a number");
      if (!std::isfinite(row[j]))
        throw InputError(path + ": line " + std::to_string(no) + ", field " +
                         std::to_string(j + 1) + ": " + f[j] + " (need a finite number)");
    }
    const std::size_t width =
        header.empty() ? (rows.empty() ? f.size() : rows[0].size()) : header.size();
    if (f.size() != width)
      throw InputError(path + ": line " + std::to_string(no) + " has " + std::to_string(f.size()) +
                       " fields, expected " + std::to_string(width));
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw InputError(path + ": no numbers in the file");
  const std::size_t columns = rows[0].size();
  const std::string key = r.key.empty() ? "0" : r.key;
  const std::size_t j = column_index(key, header, columns, path);
  SeriesInput s;
  s.source = path + " column " + key;
  for (const auto& row : rows) s.x.push_back(row[j]);
  if (!r.dt && !r.time_key.empty()) {
    const std::size_t jt = column_index(r.time_key, header, columns, path);
    std::vector<double> t;
    for (const auto& row : rows) t.push_back(row[jt]);
    if (t.size() >= 2) {
      s.dt = uniform_spacing(t, path + " column " + r.time_key);
      s.t0 = t.front();
    }
  }
  return s;
}

bool is_hdf5(const std::string& path) {
  h5::silence_errors();
  return H5Fis_hdf5(path.c_str()) > 0;
}

}  // namespace

SeriesInput read_series_input(const std::string& path, const SeriesRequest& r) {
  SeriesInput s = is_hdf5(path) ? read_hdf5(path, r) : read_text(path, r);
  if (s.x.size() < 2)
    throw InputError(s.source + ": " + std::to_string(s.x.size()) + " samples; need at least 2");
  if (r.dt) {
    if (!(std::isfinite(*r.dt) && *r.dt > 0.0))
      throw InputError("--dt " + shortest_text(*r.dt) + ": the sample spacing must be > 0 s");
    s.dt = *r.dt;
  }
  if (!(s.dt > 0.0))
    throw InputError(s.source + ": no sample spacing: give --dt S or --time KEY (the times)");
  return s;
}

}  // namespace chutewave::analysis
