#ifndef OBSLAM_CORE_SRC_FILE_LOCK_H_
#define OBSLAM_CORE_SRC_FILE_LOCK_H_

// Advisory locks (flock(2)) on small lock files. The kernel releases a lock
// when its holder exits, however it exits (SIGKILL included), so a lock that
// can be taken proves that no live process holds it.

#include <string>

#include "obslam/core/status.h"

namespace obslam::internal {

class FileLock {
 public:
  FileLock() = default;
  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&& other) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();

  // Creates `path` if missing and waits for the exclusive lock on it. The
  // lock file is deleted on release (Release or the destructor); a waiter that
  // wakes up on a deleted file retries on the new one, so that two processes
  // never both hold the lock of one path.
  static StatusOr<FileLock> Acquire(const std::string& path);
  // Creates `path` (which must not exist) holding the lock, not waiting.
  static StatusOr<FileLock> Create(const std::string& path);

  // Whether some live process holds the lock on the existing file `path`
  // (false also when `path` cannot be opened).
  static bool IsHeld(const std::string& path);

  bool held() const { return fd_ >= 0; }
  // Releases the lock; with delete_file, deletes the lock file first.
  void Release(bool delete_file = true);

 private:
  FileLock(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::string path_;
};

// "PATH: what: strerror(errno)" for a failed system call.
std::string ErrnoMessage(const std::string& path, const std::string& what, int error);

}  // namespace obslam::internal

#endif  // OBSLAM_CORE_SRC_FILE_LOCK_H_
