#ifndef OBSLAM_CORE_FILE_IO_H_
#define OBSLAM_CORE_FILE_IO_H_

// Writing output files so that no half-written file is ever left: contents go
// to a temporary file next to the target, which is renamed over it only once
// completely written and flushed.

#include <functional>
#include <string>

#include "obslam/core/status.h"

namespace obslam {

Status WriteFileAtomically(const std::string& path, const std::string& contents);

// Writes a whole folder with no partial output: `write` fills a new
// temporary sibling directory (".NAME.tmp-*"), which then replaces `dir` (an
// existing `dir` is renamed aside to ".NAME.old-*", then deleted). An existing
// `dir` is replaced only if it is empty or holds the file `marker` (a folder
// obslam wrote), so a mistyped path never deletes unrelated files.
Status ReplaceFolder(const std::string& dir, const std::string& marker,
                     const std::function<Status(const std::string& staging)>& write);

// Creates the directory and its parents if missing.
Status EnsureDirectory(const std::string& path);

}  // namespace obslam

#endif  // OBSLAM_CORE_FILE_IO_H_
