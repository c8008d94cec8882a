#pragma once
// File plumbing shared by the PNG and EXR code: atomic writes (reads go through fg::read_bounded), each turning
// errno into a diagnostic that names the file and says what to do.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "framegraph/core/diagnostics.hpp"

namespace fg::io::detail {

/// Writes `bytes` to a fresh temporary file in the directory of `path`, flushes it to disk and
/// renames it over `path`. On any failure the temporary is removed and `path` is left as it was.
bool write_file_atomically(const std::string& path, std::span<const std::uint8_t> bytes, Diagnostics& diags);

/// Records an error about `path` (the file goes in the diagnostic's location).
void report(Diagnostics& diags, const std::string& path, std::string message, std::string hint = {});

}  // namespace fg::io::detail
