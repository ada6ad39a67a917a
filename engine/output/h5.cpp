#include "output/h5.hpp"

#include <stdexcept>

#include "common/errors.hpp"

namespace chutewave::h5 {

namespace {

[[noreturn]] void write_fail(const std::string& what) {
  throw std::runtime_error("HDF5 write failed: " + what);
}

[[noreturn]] void read_fail(const std::string& file, const std::string& what) {
  throw InputError("file " + file + ": " + what);
}

Handle string_type() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!t.valid() || H5Tset_size(t, H5T_VARIABLE) < 0 || H5Tset_cset(t, H5T_CSET_UTF8) < 0)
    write_fail("variable-length string type");
  return t;
}

Handle simple_space(std::size_t rows, std::size_t cols) {
  const hsize_t dims[2] = {rows, cols};
  Handle s(H5Screate_simple(cols > 0 ? 2 : 1, dims, nullptr), H5Sclose);
  if (!s.valid()) write_fail("dataspace");
  return s;
}

void write_attr(hid_t obj, const std::string& name, hid_t type, hid_t space, const void* buf) {
  Handle a(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a, type, buf) < 0) write_fail("attribute " + name);
}

Handle open_attr(hid_t obj, const std::string& name, const std::string& file) {
  if (H5Aexists(obj, name.c_str()) <= 0) read_fail(file, "attribute '" + name + "' is missing");
  Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) read_fail(file, "attribute '" + name + "' cannot be opened");
  return a;
}

hssize_t attr_points(hid_t attr) {
  Handle s(H5Aget_space(attr), H5Sclose);
  return H5Sget_simple_extent_npoints(s);
}

Handle open_dataset(hid_t loc, const std::string& name, const std::string& file) {
  if (!has_link(loc, name)) read_fail(file, "dataset '" + name + "' is missing");
  Handle d(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) read_fail(file, "'" + name + "' is not a readable dataset");
  return d;
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

herr_t Handle::close() {
  const herr_t rc = id_ >= 0 && close_ ? close_(id_) : 0;
  id_ = H5I_INVALID_HID;
  return rc;
}

void Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = H5I_INVALID_HID;
}

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

namespace {

// File access without HDF5's advisory file locks: every file here is written once under a
// temporary name and renamed, so no two processes ever share one open for writing, and the
// locks fail on many cluster file systems (Lustre, some NFS) where SLURM jobs write.
Handle access_plist() {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
#if H5_VERSION_GE(1, 10, 7)
  if (fapl.valid()) H5Pset_file_locking(fapl, false, true);
#endif
  return fapl;
}

}  // namespace

Handle create_file(const std::string& path) {
  silence_errors();
  Handle fapl = access_plist();
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose);
  if (!f.valid())
    throw InputError("cannot create output file " + path +
                     ": check that its directory exists and is writable");
  return f;
}

Handle create_group(hid_t loc, const std::string& name) {
  Handle g(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) write_fail("group " + name);
  return g;
}

void attr_string(hid_t obj, const std::string& name, const std::string& value) {
  Handle type = string_type();
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const char* p = value.c_str();
  write_attr(obj, name, type, space, &p);
}

void attr_double(hid_t obj, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attr(obj, name, H5T_IEEE_F64LE, space, &value);
}

void attr_doubles(hid_t obj, const std::string& name, const double* values, std::size_t n) {
  Handle space = simple_space(n, 0);
  write_attr(obj, name, H5T_IEEE_F64LE, space, values);
}

void attr_int64(hid_t obj, const std::string& name, std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attr(obj, name, H5T_STD_I64LE, space, &value);
}

void attr_uint64(hid_t obj, const std::string& name, std::uint64_t value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attr(obj, name, H5T_STD_U64LE, space, &value);
}

// H5Awrite/H5Dwrite with a file type of H5T_IEEE_F64LE and a memory type of
// H5T_NATIVE_DOUBLE: on x86-64 these are the same bits, so values round-trip exactly.
void dataset_doubles(hid_t loc, const std::string& name, const double* data, std::size_t rows,
                     std::size_t cols) {
  Handle space = simple_space(rows, cols);
  Handle d(
      H5Dcreate2(loc, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose);
  if (!d.valid()) write_fail("dataset " + name);
  if (rows > 0 && H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    write_fail("dataset " + name);
}

void dataset_int64(hid_t loc, const std::string& name, const std::int64_t* data, std::size_t rows,
                   std::size_t cols) {
  Handle space = simple_space(rows, cols);
  Handle d(
      H5Dcreate2(loc, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose);
  if (!d.valid()) write_fail("dataset " + name);
  if (rows > 0 && H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    write_fail("dataset " + name);
}

void dataset_string(hid_t loc, const std::string& name, const std::string& value) {
  Handle type = string_type();
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle d(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Dclose);
  const char* p = value.c_str();
  if (!d.valid() || H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0)
    write_fail("dataset " + name);
}

Handle open_file(const std::string& path) {
  silence_errors();
  if (H5Fis_hdf5(path.c_str()) <= 0)
    read_fail(path, "does not exist, cannot be read, or is not an HDF5 file");
  Handle fapl = access_plist();
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl), H5Fclose);
  if (!f.valid()) read_fail(path, "cannot be opened as HDF5 (truncated or damaged?)");
  return f;
}

Handle open_group(hid_t loc, const std::string& name, const std::string& file) {
  if (!has_link(loc, name)) read_fail(file, "group '" + name + "' is missing");
  Handle g(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) read_fail(file, "'" + name + "' is not a group");
  return g;
}

bool has_link(hid_t loc, const std::string& name) {
  // H5Lexists checks one path component at a time, so walk "a/b/c" from the start.
  std::string::size_type pos = 0;
  while (true) {
    const auto next = name.find('/', pos);
    const std::string prefix = name.substr(0, next);
    if (!prefix.empty() && H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

bool has_attr(hid_t obj, const std::string& name) { return H5Aexists(obj, name.c_str()) > 0; }

std::string read_attr_string(hid_t obj, const std::string& name, const std::string& file) {
  Handle a = open_attr(obj, name, file);
  Handle ftype(H5Aget_type(a), H5Tclose);
  if (H5Tget_class(ftype) != H5T_STRING || H5Tis_variable_str(ftype) <= 0 || attr_points(a) != 1)
    read_fail(file, "attribute '" + name + "' is not a string");
  Handle type = string_type();
  char* p = nullptr;
  if (H5Aread(a, type, &p) < 0 || p == nullptr)
    read_fail(file, "attribute '" + name + "' cannot be read");
  std::string s(p);
  H5free_memory(p);
  return s;
}

std::vector<double> read_attr_doubles(hid_t obj, const std::string& name, const std::string& file) {
  Handle a = open_attr(obj, name, file);
  Handle ftype(H5Aget_type(a), H5Tclose);
  if (H5Tget_class(ftype) != H5T_FLOAT && H5Tget_class(ftype) != H5T_INTEGER)
    read_fail(file, "attribute '" + name + "' is not numeric");
  std::vector<double> v(static_cast<std::size_t>(attr_points(a)));
  if (!v.empty() && H5Aread(a, H5T_NATIVE_DOUBLE, v.data()) < 0)
    read_fail(file, "attribute '" + name + "' cannot be read as numbers");
  return v;
}

double read_attr_double(hid_t obj, const std::string& name, const std::string& file) {
  const auto v = read_attr_doubles(obj, name, file);
  if (v.size() != 1) read_fail(file, "attribute '" + name + "' is not a single number");
  return v[0];
}

std::int64_t read_attr_int64(hid_t obj, const std::string& name, const std::string& file) {
  Handle a = open_attr(obj, name, file);
  Handle ftype(H5Aget_type(a), H5Tclose);
  std::int64_t v = 0;
  if (H5Tget_class(ftype) != H5T_INTEGER || attr_points(a) != 1 ||
      H5Aread(a, H5T_NATIVE_INT64, &v) < 0)
    read_fail(file, "attribute '" + name + "' is not a single integer");
  return v;
}

std::uint64_t read_attr_uint64(hid_t obj, const std::string& name, const std::string& file) {
  Handle a = open_attr(obj, name, file);
  Handle ftype(H5Aget_type(a), H5Tclose);
  std::uint64_t v = 0;
  if (H5Tget_class(ftype) != H5T_INTEGER || attr_points(a) != 1 ||
      H5Aread(a, H5T_NATIVE_UINT64, &v) < 0)
    read_fail(file, "attribute '" + name + "' is not a single integer");
  return v;
}

std::vector<double> read_doubles(hid_t loc, const std::string& name, const std::string& file,
                                 int rank, std::size_t cols, std::size_t* rows) {
  Handle d = open_dataset(loc, name, file);
  Handle space(H5Dget_space(d), H5Sclose);
  hsize_t dims[2] = {0, 0};
  const int r = H5Sget_simple_extent_ndims(space);
  Handle ftype(H5Dget_type(d), H5Tclose);
  if (r != rank || H5Tget_class(ftype) != H5T_FLOAT)
    read_fail(file, "dataset '" + name + "' should be a rank-" + std::to_string(rank) +
                        " array of floats");
  H5Sget_simple_extent_dims(space, dims, nullptr);
  if (rank == 2 && cols > 0 && dims[1] != cols)
    read_fail(file, "dataset '" + name + "' should have " + std::to_string(cols) + " columns");
  const std::size_t n = rank == 2 ? dims[0] * dims[1] : dims[0];
  std::vector<double> v(n);
  if (n > 0 && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    read_fail(file, "dataset '" + name + "' cannot be read (truncated?)");
  if (rows) *rows = dims[0];
  return v;
}

std::vector<std::int64_t> read_int64(hid_t loc, const std::string& name, const std::string& file) {
  Handle d = open_dataset(loc, name, file);
  Handle space(H5Dget_space(d), H5Sclose);
  Handle ftype(H5Dget_type(d), H5Tclose);
  if (H5Sget_simple_extent_ndims(space) != 1 || H5Tget_class(ftype) != H5T_INTEGER)
    read_fail(file, "dataset '" + name + "' should be a rank-1 array of integers");
  std::vector<std::int64_t> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  if (!v.empty() && H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    read_fail(file, "dataset '" + name + "' cannot be read (truncated?)");
  return v;
}

std::string read_string_dataset(hid_t loc, const std::string& name, const std::string& file) {
  Handle d = open_dataset(loc, name, file);
  Handle ftype(H5Dget_type(d), H5Tclose);
  if (H5Tget_class(ftype) != H5T_STRING || H5Tis_variable_str(ftype) <= 0)
    read_fail(file, "dataset '" + name + "' is not a string");
  Handle type = string_type();
  char* p = nullptr;
  if (H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0 || p == nullptr)
    read_fail(file, "dataset '" + name + "' cannot be read");
  std::string s(p);
  H5free_memory(p);
  return s;
}

std::vector<std::string> member_names(hid_t group) {
  H5G_info_t info;
  std::vector<std::string> names;
  if (H5Gget_info(group, &info) < 0) return names;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len =
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len < 0) continue;
    std::string s(static_cast<std::size_t>(len), '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, s.data(), s.size() + 1,
                       H5P_DEFAULT);
    names.push_back(s);
  }
  return names;
}

}  // namespace chutewave::h5
