#pragma once
// The output folder of `fg bench` and `fg tune`: checked before any device work, so that a folder
// fg did not make is written into only when asked (--force), each path fg writes is of the kind
// it writes (a file where it writes a file, a folder where it writes a folder), and nothing but
// fg's own files is ever replaced or removed. Never a recursive delete.

#include <string>
#include <string_view>
#include <vector>

#include "framegraph/core/diagnostics.hpp"

namespace fg::cli::bench {

/// run.txt's first line: the command that made the folder.
inline constexpr std::string_view kBenchTitle = "fg bench", kTuneTitle = "fg tune";

/// Whether `text` (a run.txt) is one fg bench or fg tune wrote.
bool is_run_file(std::string_view text);

/// Checks `out` before anything is measured or written. A folder that exists, is not empty and
/// holds no run.txt of fg's is refused, naming its first entry, unless `force`; each of `files`
/// and `dirs` (relative to `out`) that exists must be a regular file, or a folder. False with an
/// error naming the path in `diags`; `usage` is set when the command line can fix it.
bool check_out_dir(const std::string& out, const std::vector<std::string>& files, const std::vector<std::string>& dirs,
                   bool force, Diagnostics& diags, bool& usage);

/// The files and folders under --out that fg bench (and, with `tune`, fg tune) writes.
std::vector<std::string> out_files(bool tune);
std::vector<std::string> out_dirs();

/// Whether `name` is a crop file fg writes (crop_stem's, or a camera's reference crop).
bool is_crop_name(std::string_view name);

/// Removes from `dir` the crop files fg writes, and nothing else. False with an error naming the
/// file that could not be removed.
bool remove_crops(const std::string& dir, Diagnostics& diags);

}  // namespace fg::cli::bench
