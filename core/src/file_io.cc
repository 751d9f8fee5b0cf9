#include "obslam/core/file_io.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <random>

#include "file_lock.h"

namespace obslam {

namespace {

// Writes all of `data` to `fd`; false with errno set on failure.
bool WriteAll(int fd, const std::string& data) {
  std::size_t written = 0;
  while (written < data.size()) {
    const ssize_t n = ::write(fd, data.data() + written, data.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    written += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

Status WriteFileAtomically(const std::string& path, const std::string& contents) {
  std::random_device rd;
  const std::string tmp = path + ".tmp" + std::to_string(rd());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return Status::Error(internal::ErrnoMessage(path, "cannot create file", errno));
  // The cause (ENOSPC "No space left on device", EFBIG "File too large",
  // EDQUOT "Disk quota exceeded", EIO) comes from write(2), or from close(2)
  // on file systems that report late (NFS).
  if (!WriteAll(fd, contents)) {
    const int error = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    return Status::Error(internal::ErrnoMessage(path, "write failed", error));
  }
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    return Status::Error(internal::ErrnoMessage(path, "write failed", error));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    return Status::Error(internal::ErrnoMessage(path, "cannot rename into place", error));
  }
  return Status::Ok();
}

Status EnsureDirectory(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec || !std::filesystem::is_directory(path)) {
    return Status::Error(path + ": cannot create directory" + (ec ? ": " + ec.message() : ""));
  }
  return Status::Ok();
}

std::uint64_t AvailableBytes(const std::string& path) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(path, ec);
  while (!ec && !p.empty()) {
    struct statvfs st{};
    if (::statvfs(p.c_str(), &st) == 0) return static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize;
    if (p == p.parent_path()) break;
    p = p.parent_path();
  }
  return UINT64_MAX;
}

}  // namespace obslam
