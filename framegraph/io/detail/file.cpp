#include "framegraph/io/detail/file.hpp"
#include "framegraph/io/file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <system_error>

namespace fg::io::detail {

namespace {

std::string errno_text(int err) { return std::generic_category().message(err); }

// A temporary file beside the target. Until released it is unlinked on destruction, so no
// failure path can leave debris next to the user's files.
class TempFile {
 public:
  TempFile() = default;
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!name_.empty()) ::unlink(name_.c_str());
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  // Creates `<dir>/.<file>.tmp.<unique>` with O_EXCL. We pick the name ourselves rather than use
  // mkstemp so the file is created with mode 0666 and the umask applies, exactly as for a plain
  // create; mkstemp would force 0600. Returns 0 or the errno of the failure.
  int create(const std::filesystem::path& target) {
    static std::atomic<unsigned> counter{0};
    const auto dir = target.parent_path();
    const std::string base = '.' + target.filename().string() + ".tmp.";
    for (int attempt = 0; attempt < 64; ++attempt) {
      const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
      const std::string unique = std::to_string(::getpid()) + "." + std::to_string(counter++) + "." +
                                 std::to_string(static_cast<unsigned long long>(ticks) % 1000000007ull);
      std::string name = (dir / (base + unique)).string();
      const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd >= 0) {
        fd_ = fd;
        name_ = std::move(name);
        return 0;
      }
      if (errno != EEXIST) return errno;
    }
    return EEXIST;
  }

  int fd() const { return fd_; }
  const std::string& name() const { return name_; }

  // close() is where NFS and some quota systems report deferred write errors, so it is checked.
  // Returns 0 or the errno.
  int close() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc == 0 ? 0 : errno;
  }

  // The file now lives under its final name; there is nothing left to clean up.
  void release() { name_.clear(); }

 private:
  int fd_ = -1;
  std::string name_;
};

int write_all(int fd, std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

// Creating the temporary is the first thing to touch the directory, so it is where a missing
// directory or a permission problem shows up; say which directory, not just the errno.
void report_create_failure(Diagnostics& diags, const std::string& path, const std::string& dir, int err) {
  switch (err) {
    case ENOENT:
      report(diags, path, "cannot write: directory '" + dir + "' does not exist", "create the directory first");
      return;
    case ENOTDIR:
      report(diags, path, "cannot write: '" + dir + "' is not a directory (part of the path is a regular file)");
      return;
    case EACCES:
    case EPERM:
      report(diags, path, "cannot write: permission denied creating a file in '" + dir + "'",
             "check the directory's owner and permissions");
      return;
    case EROFS:
      report(diags, path, "cannot write: '" + dir + "' is on a read-only file system");
      return;
    default:
      report(diags, path, "cannot write: creating a temporary file in '" + dir + "' failed: " + errno_text(err));
      return;
  }
}

// Failures after the temporary exists: the disk filled up, a size limit hit, an I/O error.
void report_write_failure(Diagnostics& diags, const std::string& path, const std::string& step, int err) {
  std::string hint;
  if (err == ENOSPC || err == EDQUOT) hint = "free some disk space (or raise the quota) and retry";
  if (err == EFBIG) hint = "the file is larger than the process file-size limit (ulimit -f) allows";
  report(diags, path, "cannot write: " + step + " failed: " + errno_text(err) + "; the file was not changed",
         std::move(hint));
}

}  // namespace

void report(Diagnostics& diags, const std::string& path, std::string message, std::string hint) {
  diags.error(SourceLoc{path, 0, 0}, std::move(message), std::move(hint));
}

bool write_file_atomically(const std::string& path, std::span<const std::uint8_t> bytes, Diagnostics& diags) {
  const std::filesystem::path target(path);
  if (!target.has_filename()) {
    report(diags, path, "cannot write: the path names a directory, not a file");
    return false;
  }
  const std::string dir = target.has_parent_path() ? target.parent_path().string() : ".";
  TempFile temp;
  if (const int err = temp.create(target); err != 0) {
    report_create_failure(diags, path, dir, err);
    return false;
  }
  if (const int err = write_all(temp.fd(), bytes); err != 0) {
    report_write_failure(diags, path, "writing", err);
    return false;
  }
  // Without the fsync a crash soon after the rename can leave an empty file under the new name on
  // some file systems: exactly the half-written result this function exists to prevent.
  if (::fsync(temp.fd()) != 0) {
    const int err = errno;
    report_write_failure(diags, path, "flushing to disk", err);
    return false;
  }
  if (const int err = temp.close(); err != 0) {
    report_write_failure(diags, path, "closing", err);
    return false;
  }
  if (::rename(temp.name().c_str(), path.c_str()) != 0) {
    const int err = errno;
    if (err == EISDIR) {
      report(diags, path, "cannot write: a directory already exists at this path");
    } else {
      report_write_failure(diags, path, "renaming the temporary file into place", err);
    }
    return false;
  }
  temp.release();
  // Persist the rename itself. Best effort: the new file is complete either way, and some file
  // systems refuse fsync on a directory.
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
  return true;
}

}  // namespace fg::io::detail

namespace fg::io {

bool write_text_file(const std::string& path, const std::string& text, Diagnostics& diags) {
  return detail::write_file_atomically(
      path, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}, diags);
}

}  // namespace fg::io
