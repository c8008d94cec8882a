#include "framegraph/core/read.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace fg {
namespace {

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

std::string open_problem(int err) {
  if (err == ENOENT) return "cannot read: file not found";
  if (err == EACCES) return "cannot read: permission denied";
  if (err == ELOOP) return "cannot read: too many levels of symbolic links";
  return std::string("cannot read: ") + std::strerror(err);
}

std::string kind_problem(unsigned mode) {
  return "cannot read: it is " + std::string(file_kind_name(mode)) + ", not a regular file";
}

// Opens without blocking, so a FIFO with no writer does not hang the open; the descriptor's own
// fstat then refuses everything but a regular file.
int open_regular(const std::string& path, std::string& problem, std::uint64_t& size) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) {
    problem = open_problem(errno);
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    problem = open_problem(errno);
    ::close(fd);
    return -1;
  }
  if (!S_ISREG(st.st_mode)) {
    problem = kind_problem(st.st_mode);
    ::close(fd);
    return -1;
  }
  size = static_cast<std::uint64_t>(st.st_size);
  return fd;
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

std::string regular_file_problem(const std::string& path, std::uint64_t* size) {
  std::string problem;
  std::uint64_t bytes = 0;
  Fd f{open_regular(path, problem, bytes)};
  if (f.fd < 0) return problem;
  if (size) *size = bytes;
  return {};
}

std::optional<std::string> read_bounded(const std::string& path, const ReadLimit& limit, Diagnostics& diags) {
  std::string problem;
  std::uint64_t size = 0;
  Fd f{open_regular(path, problem, size)};
  if (f.fd < 0) {
    const bool missing = problem == "cannot read: file not found";
    diags.error({path, 0, 0}, problem,
                missing ? "check the path and the working directory"
                        : "give the path of " + std::string(limit.what.empty() ? "a file" : "the " + std::string(limit.what)));
    return std::nullopt;
  }
  if (size > limit.max_bytes) {
    too_large(path, limit, diags);
    return std::nullopt;
  }
  // A regular file never blocks, but clear O_NONBLOCK anyway so a read is never cut short.
  const int flags = ::fcntl(f.fd, F_GETFL);
  if (flags >= 0) ::fcntl(f.fd, F_SETFL, flags & ~O_NONBLOCK);
  std::string out;
  out.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(f.fd, chunk, sizeof chunk);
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
