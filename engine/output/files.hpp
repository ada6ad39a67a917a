#pragma once
// Pieces shared by the run-file and checkpoint writers/readers (internal to output/).
#include <functional>
#include <string>
#include <string_view>

#include "output/h5.hpp"
#include "output/output.hpp"

namespace chutewave::detail {

// Calls output_testing::fault_hook (if set) at a named stage of a writer.
void fault_point(std::string_view stage);

// Writes a file under "<path>.tmp", makes it durable (fsync), then renames it onto path and
// syncs the directory: readers see either the old complete file or the new complete file.
// If write throws, the temporary is removed and path is untouched.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write);

// Root attributes of docs/design.md §3 (format given), filling writer-side fields of info.
void write_info(hid_t root, const char* format, const RunInfo& info);
void read_info(hid_t root, const std::string& file, RunInfo& info);
// /series, /profiles, /snapshots.
void write_record(hid_t root, const RunRecord& record);
void read_record(hid_t root, const std::string& file, RunRecord& record);
// Checks the format attribute; returns it. InputError naming the file otherwise.
std::string check_format(hid_t root, const std::string& file);

}  // namespace chutewave::detail
