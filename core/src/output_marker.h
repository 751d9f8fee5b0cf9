#ifndef OBSLAM_CORE_SRC_OUTPUT_MARKER_H_
#define OBSLAM_CORE_SRC_OUTPUT_MARKER_H_

// The marker file of an output folder (output_folder.h), obslam-output.txt:
//   # comment lines (what the file is)
//   command refine                  the subcommand that wrote the folder ([a-z_]+)
//   run 5c1f0e9a7b3d2c41            16 hex digits, one per run
//   pid 12345                       the writing process
//   dir figures/                    every folder the run wrote, and every
//   file 2048 1700000000123456789 figures/position.png
//                                   file with its size [bytes] and
//                                   modification time [ns since 1970]; paths
//                                   relative, '/'-separated, folders end in '/'
// The marker itself is not listed. Any other line makes the file invalid. A
// listed file whose size or modification time has changed since is no longer
// the run's (someone replaced or edited it).

#include <map>
#include <optional>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "obslam/core/status.h"

namespace obslam::internal {

inline constexpr char kMarkerFile[] = "obslam-output.txt";

struct FileStamp {
  long long size = 0;
  long long mtime_ns = 0;
  bool operator==(const FileStamp& o) const { return size == o.size && mtime_ns == o.mtime_ns; }
};

struct OutputMarker {
  std::string command;
  std::string run;
  long long pid = 0;
  std::set<std::string> dirs;              // "figures/"
  std::map<std::string, FileStamp> files;  // "figures/position.png"
};

// The marker of the entries now in `dir` (skipping the top-level names in
// `skip`).
OutputMarker MarkerOfFolder(const std::string& dir, const std::set<std::string>& skip);

// The entries of `dir` that `marker` lists and that are unchanged: its
// folders that are folders, its files with the same size and time.
std::set<std::string> UnchangedEntries(const std::string& dir, const OutputMarker& marker);

std::string MarkerText(const OutputMarker& marker);

// The marker of `dir`: nullopt when the folder has none, an error naming the
// file and line when it is not a marker.
StatusOr<std::optional<OutputMarker>> ReadMarker(const std::string& dir);

// The entries of `dir` (relative paths, folders ending in '/'), depth first,
// sorted, not following symbolic links. With `owned`, only the entries not in
// it: a folder in `owned` is entered, any other entry is listed and not
// entered. `skip` names top-level entries left out (the marker, a lock file).
std::vector<std::string> ListEntries(const std::string& dir, const std::set<std::string>* owned,
                                     const std::set<std::string>& skip);

// "a, b, c (and 4 more)": at most `shown` names.
std::string NameList(const std::vector<std::string>& names, std::size_t shown = 8);

}  // namespace obslam::internal

#endif  // OBSLAM_CORE_SRC_OUTPUT_MARKER_H_
