#ifndef OBSLAM_CORE_SRC_REGULAR_FILE_H_
#define OBSLAM_CORE_SRC_REGULAR_FILE_H_

// Opening input files: only regular files are read. A FIFO would block the
// reader forever, a device (/dev/zero) never ends or has no size, a directory
// is not a file. The file is opened without blocking (O_NONBLOCK, so opening
// a FIFO does not wait for a writer) and checked on the open descriptor, so
// what is checked is what is read.

#include <cstddef>
#include <cstdint>
#include <string>

#include "obslam/core/status.h"

namespace obslam::internal {

class InputFile {
 public:
  InputFile() = default;
  InputFile(InputFile&& other) noexcept;
  InputFile& operator=(InputFile&& other) noexcept;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile();

  // Errors: "PATH: cannot open: No such file or directory", "PATH: is a
  // directory, not a file", "PATH: is a FIFO (named pipe), not a regular
  // file", "PATH: is a character device, not a regular file", ...
  static StatusOr<InputFile> Open(const std::string& path);

  std::uint64_t size() const { return size_; }
  // Reads up to `n` bytes into `buffer`; 0 at the end of the file.
  StatusOr<std::size_t> Read(char* buffer, std::size_t n);

 private:
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::string path_;
};

// "1.5 GiB", "16 MiB", "312 bytes".
std::string ByteSizeText(std::uint64_t bytes);

// The whole of a regular file of at most `max_bytes`; a larger file is an
// error naming its size and the limit.
StatusOr<std::string> ReadRegularFile(const std::string& path, std::uint64_t max_bytes);

// Whether anything (a file, a folder, a FIFO, a dangling link) has this name.
bool PathExists(const std::string& path);

}  // namespace obslam::internal

#endif  // OBSLAM_CORE_SRC_REGULAR_FILE_H_
