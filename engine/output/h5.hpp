#pragma once
// Thin RAII layer over the HDF5 C API for the run and checkpoint files (internal to output/).
// Writing failures throw std::runtime_error; reading failures throw InputError naming the file
// and the object, because what is read is always a file a user handed us.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace chutewave::h5 {

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), close_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle() { reset(); }
  void reset();
  // Closes now and reports HDF5's status (a file's close is where its last data is flushed).
  herr_t close();
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

void silence_errors();  // HDF5 prints its error stack by default; we report our own messages

// --- writing ---------------------------------------------------------------------------------
Handle create_file(const std::string& path);  // truncates; InputError if it cannot be created
Handle create_group(hid_t loc, const std::string& name);
void attr_string(hid_t obj, const std::string& name, const std::string& value);
void attr_double(hid_t obj, const std::string& name, double value);
void attr_doubles(hid_t obj, const std::string& name, const double* values, std::size_t n);
void attr_int64(hid_t obj, const std::string& name, std::int64_t value);
void attr_uint64(hid_t obj, const std::string& name, std::uint64_t value);
// Dataset of shape [rows] (cols == 0) or [rows, cols], contiguous, row-major.
void dataset_doubles(hid_t loc, const std::string& name, const double* data, std::size_t rows,
                     std::size_t cols = 0);
void dataset_int64(hid_t loc, const std::string& name, const std::int64_t* data, std::size_t rows,
                   std::size_t cols = 0);
void dataset_string(hid_t loc, const std::string& name, const std::string& value);

// --- reading (file is the path used in messages) ---------------------------------------------
Handle open_file(const std::string& path);  // InputError: missing, unreadable or not HDF5
Handle open_group(hid_t loc, const std::string& name, const std::string& file);
bool has_link(hid_t loc, const std::string& name);
bool has_attr(hid_t obj, const std::string& name);
std::string read_attr_string(hid_t obj, const std::string& name, const std::string& file);
double read_attr_double(hid_t obj, const std::string& name, const std::string& file);
std::vector<double> read_attr_doubles(hid_t obj, const std::string& name, const std::string& file);
std::int64_t read_attr_int64(hid_t obj, const std::string& name, const std::string& file);
std::uint64_t read_attr_uint64(hid_t obj, const std::string& name, const std::string& file);
// Reads a dataset of doubles; checks its rank (1 or 2) and, if cols > 0, its second dimension.
std::vector<double> read_doubles(hid_t loc, const std::string& name, const std::string& file,
                                 int rank, std::size_t cols, std::size_t* rows = nullptr);
std::vector<std::int64_t> read_int64(hid_t loc, const std::string& name, const std::string& file);
std::string read_string_dataset(hid_t loc, const std::string& name, const std::string& file);
std::vector<std::string> member_names(hid_t group);

}  // namespace chutewave::h5
