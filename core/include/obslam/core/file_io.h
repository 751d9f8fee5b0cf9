#ifndef OBSLAM_CORE_FILE_IO_H_
#define OBSLAM_CORE_FILE_IO_H_

// Writing output files so that no half-written file is ever left: contents go
// to a temporary file next to the target, which is renamed over it only once
// completely written. A failed write says why, from errno:
//   "out/imu.csv: write failed: No space left on device"

#include <cstdint>
#include <string>

#include "obslam/core/status.h"

namespace obslam {

Status WriteFileAtomically(const std::string& path, const std::string& contents);

// Whole output folders: output_folder.h.

// Creates the directory and its parents if missing.
Status EnsureDirectory(const std::string& path);

// Bytes free for an unprivileged writer on the file system that holds `path`
// (or its nearest existing parent); the largest value when unknown.
std::uint64_t AvailableBytes(const std::string& path);

}  // namespace obslam

#endif  // OBSLAM_CORE_FILE_IO_H_
