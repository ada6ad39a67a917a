#pragma once
// Small RAII layer over the HDF5 C API for the analysis: reading the run format of docs/design.md
// §3 and writing the spectrum file. Every failure is an InputError naming the file and the object.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace chutewave::analysis::h5 {

// Owns one HDF5 identifier and closes it with the matching H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle();
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// Turns off HDF5's own error printing; our messages replace it.
void silence_errors();

Handle open_read(const std::string& path);
// Creates (truncates) a file.
Handle create(const std::string& path);

bool has_attribute(hid_t obj, const std::string& name);
// Reads a string attribute stored either as variable-length or fixed-length string.
std::string read_string_attribute(hid_t obj, const std::string& name, const std::string& where);
double read_double_attribute(hid_t obj, const std::string& name, const std::string& where);
std::int64_t read_int_attribute(hid_t obj, const std::string& name, const std::string& where);

// True if every link on the '/'-separated path exists.
bool has_object(hid_t file, const std::string& path);
// Reads a double dataset of any rank; dims receives its shape.
std::vector<double> read_doubles(hid_t file, const std::string& path, const std::string& where,
                                 std::vector<hsize_t>& dims);

void write_string_attribute(hid_t obj, const std::string& name, const std::string& value);
void write_double_attribute(hid_t obj, const std::string& name, double value);
void write_int_attribute(hid_t obj, const std::string& name, std::int64_t value);
void write_doubles_attribute(hid_t obj, const std::string& name, const std::vector<double>& v);
// Writes a double dataset with the given shape (rows, or rows x cols); creates parent groups.
void write_doubles(hid_t file, const std::string& path, const std::vector<double>& data,
                   const std::vector<hsize_t>& dims);

}  // namespace chutewave::analysis::h5
