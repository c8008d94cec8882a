#pragma once
// Reading an input file with a bound. Every file fg reads (graphs, rules, scenes, images, plugins,
// results) goes through here: the path must name a regular file (checked on the open descriptor,
// not the name, so a link to /dev/zero or a FIFO is refused rather than read forever), and the
// size limit is checked while reading as well as before, so a file that grows is cut off too.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "framegraph/core/diagnostics.hpp"

namespace fg {

struct ReadLimit {
  std::uint64_t max_bytes;  ///< a file larger than this is refused, naming the limit
  std::string_view what;    ///< what the file should be, for messages: "pipeline file", "glTF scene"
  std::string_view hint;    ///< what to do when it is too large; empty for a generic hint
};

/// The whole contents of `path`. nullopt with an error naming `path` when it cannot be opened,
/// is not a regular file (a directory, a pipe, a device, a socket), or is larger than the limit.
std::optional<std::string> read_bounded(const std::string& path, const ReadLimit& limit, Diagnostics& diags);

/// Why `path` cannot be read as a regular file, or empty when it can: the same checks as
/// read_bounded without reading (for files another library opens, such as a plugin for dlopen).
/// Sets `size` to the file's size when it can be read.
std::string regular_file_problem(const std::string& path, std::uint64_t* size = nullptr);

/// A regular file opened for reading, as read_bounded opens it: without blocking (a FIFO's open
/// returns at once), then checked on the descriptor. For readers that want part of a file (a glTF
/// buffer's byteLength, an ELF header). Closed with the object.
class RegularFile {
 public:
  explicit RegularFile(const std::string& path);
  ~RegularFile();
  RegularFile(const RegularFile&) = delete;
  RegularFile& operator=(const RegularFile&) = delete;

  bool ok() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  std::uint64_t size() const { return size_; }
  /// Why it could not be opened: "file not found", "it is a FIFO (named pipe), not a regular
  /// file", ...; empty when ok().
  const std::string& problem() const { return problem_; }
  /// Reads `n` bytes at `offset` into `out`; false at a read error or when the file ends first.
  bool read_at(void* out, std::size_t n, std::uint64_t offset) const;

 private:
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::string problem_;
};

/// "a directory", "a FIFO (named pipe)", "a character device", ... for an st_mode.
std::string_view file_kind_name(unsigned mode);

}  // namespace fg
