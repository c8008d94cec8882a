#pragma once
// Text files written the way images are: atomically, so a failed or interrupted write leaves the
// previous file (or none), never a half-written one.

#include <string>

#include "framegraph/core/diagnostics.hpp"

namespace fg::io {

/// Writes `text` to a temporary file beside `path`, flushes it to disk and renames it over `path`.
/// False with an error naming `path` (and what to do) in `diags`; `path` is then left as it was.
bool write_text_file(const std::string& path, const std::string& text, Diagnostics& diags);

}  // namespace fg::io
