#include "framegraph/core/read.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace fg {
namespace {

std::string open_problem(int err) {
  if (err == ENOENT) return "file not found";
  if (err == EACCES) return "permission denied";
  if (err == ELOOP) return "too many levels of symbolic links";
  return std::strerror(err);
}

std::string hint_for(const ReadLimit& limit) {
  if (!limit.hint.empty()) return std::string(limit.hint);
  return "is this the right file?";
}

void too_large(const std::string& path, const ReadLimit& limit, Diagnostics& diags) {
  diags.error({path, 0, 0},
              "the " + std::string(limit.what.empty() ? "file" : limit.what) + " is larger than the limit of " +
                  std::to_string(limit.max_bytes) + " bytes",
              hint_for(limit));
}

}  // namespace

std::string_view file_kind_name(unsigned mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISREG(mode)) return "a regular file";
  return "not a regular file";
}

RegularFile::RegularFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) {
    problem_ = open_problem(errno);
    return;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    problem_ = open_problem(errno);
    ::close(fd);
    return;
  }
  if (!S_ISREG(st.st_mode)) {
    problem_ = "it is " + std::string(file_kind_name(st.st_mode)) + ", not a regular file";
    ::close(fd);
    return;
  }
  // A regular file never blocks; cleared anyway so that no read is ever cut short.
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  fd_ = fd;
  size_ = static_cast<std::uint64_t>(st.st_size);
}

RegularFile::~RegularFile() {
  if (fd_ >= 0) ::close(fd_);
}

bool RegularFile::read_at(void* out, std::size_t n, std::uint64_t offset) const {
  auto* p = static_cast<char*>(out);
  std::size_t done = 0;
  while (done < n) {
    const ssize_t got = ::pread(fd_, p + done, n - done, static_cast<off_t>(offset + done));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    done += static_cast<std::size_t>(got);
  }
  return true;
}

std::string regular_file_problem(const std::string& path, std::uint64_t* size) {
  const RegularFile f(path);
  if (!f.ok()) return "cannot read: " + f.problem();
  if (size) *size = f.size();
  return {};
}

std::optional<std::string> read_bounded(const std::string& path, const ReadLimit& limit, Diagnostics& diags) {
  const RegularFile f(path);
  if (!f.ok()) {
    const bool missing = f.problem() == "file not found";
    diags.error(
        {path, 0, 0}, "cannot read: " + f.problem(),
        missing ? "check the path and the working directory"
                : "give the path of " + std::string(limit.what.empty() ? "a file" : "the " + std::string(limit.what)));
    return std::nullopt;
  }
  if (f.size() > limit.max_bytes) {
    too_large(path, limit, diags);
    return std::nullopt;
  }
  std::string out;
  out.reserve(static_cast<std::size_t>(f.size()));
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(f.fd(), chunk, sizeof chunk);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      diags.error({path, 0, 0}, std::string("cannot read: ") + std::strerror(errno));
      return std::nullopt;
    }
    if (out.size() + static_cast<std::size_t>(n) > limit.max_bytes) {  // it grew while being read
      too_large(path, limit, diags);
      return std::nullopt;
    }
    out.append(chunk, static_cast<std::size_t>(n));
  }
  return out;
}

}  // namespace fg
