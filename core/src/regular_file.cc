#include "regular_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>

#include "file_lock.h"

namespace obslam::internal {

namespace {

const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return nullptr;
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

InputFile::InputFile(InputFile&& other) noexcept
    : fd_(other.fd_), size_(other.size_), path_(std::move(other.path_)) {
  other.fd_ = -1;
}

InputFile& InputFile::operator=(InputFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    size_ = other.size_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
  }
  return *this;
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

StatusOr<InputFile> InputFile::Open(const std::string& path) {
  if (path.empty()) return Status::Error("(empty path): no file name given");
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    if (error == EISDIR) return Status::Error(path + ": is a directory, not a file");
    return Status::Error(ErrnoMessage(path, "cannot open", error));
  }
  struct stat st{};
  if (::fstat(fd, &st) != 0) {
    const int error = errno;
    ::close(fd);
    return Status::Error(ErrnoMessage(path, "cannot read", error));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    const char* kind = KindOf(st.st_mode);
    if (kind == nullptr) return Status::Error(path + ": is a directory, not a file");
    return Status::Error(path + ": is " + kind + ", not a regular file; obslam reads regular files only");
  }
  // Reads of a regular file do not block; clear the flag all the same.
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  InputFile file;
  file.fd_ = fd;
  file.size_ = static_cast<std::uint64_t>(st.st_size);
  file.path_ = path;
  return file;
}

StatusOr<std::size_t> InputFile::Read(char* buffer, std::size_t n) {
  while (true) {
    const ssize_t got = ::read(fd_, buffer, n);
    if (got >= 0) return static_cast<std::size_t>(got);
    if (errno != EINTR) return Status::Error(ErrnoMessage(path_, "cannot read", errno));
  }
}

std::string ByteSizeText(std::uint64_t bytes) {
  constexpr double kKiB = 1024.0;
  const double b = static_cast<double>(bytes);
  char text[32];
  if (b < kKiB) {
    std::snprintf(text, sizeof(text), "%llu bytes", static_cast<unsigned long long>(bytes));
  } else if (b < kKiB * kKiB) {
    std::snprintf(text, sizeof(text), "%.3g KiB", b / kKiB);
  } else if (b < kKiB * kKiB * kKiB) {
    std::snprintf(text, sizeof(text), "%.3g MiB", b / (kKiB * kKiB));
  } else {
    std::snprintf(text, sizeof(text), "%.3g GiB", b / (kKiB * kKiB * kKiB));
  }
  return text;
}

StatusOr<std::string> ReadRegularFile(const std::string& path, std::uint64_t max_bytes) {
  StatusOr<InputFile> file = InputFile::Open(path);
  if (!file.ok()) return file.status();
  if (file.value().size() > max_bytes) {
    return Status::Error(path + ": " + ByteSizeText(file.value().size()) + ", larger than the limit of " +
                         ByteSizeText(max_bytes) + " for this kind of file");
  }
  std::string text(static_cast<std::size_t>(file.value().size()), '\0');
  std::size_t filled = 0;
  while (filled < text.size()) {
    StatusOr<std::size_t> got = file.value().Read(text.data() + filled, text.size() - filled);
    if (!got.ok()) return got.status();
    if (got.value() == 0) break;  // the file shrank while being read
    filled += got.value();
  }
  text.resize(filled);
  return text;
}

bool PathExists(const std::string& path) {
  struct stat st{};
  return ::lstat(path.c_str(), &st) == 0;
}

}  // namespace obslam::internal
