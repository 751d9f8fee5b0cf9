#ifndef OBSLAM_CORE_OUTPUT_FOLDER_H_
#define OBSLAM_CORE_OUTPUT_FOLDER_H_

// Output folders (`--out DIR` of simulate, refine, ekf, bench, demo): what a
// run may replace, and how it replaces it so that no kill loses data.
//
// Marker. Every output folder holds obslam-output.txt, written last: the
// command that wrote the folder, a run id, and every file and folder the run
// wrote. Its presence marks a complete folder.
//
// What DIR may be:
//   - missing, or an empty folder: written;
//   - a folder marked as the output of the same command: replaced as a whole;
//   - never a folder that is or holds one of the run's inputs (--dataset,
//     --scenario and the files it names), and never a symbolic link or a file.
// Anything else in DIR — the entries a same-command marker does not list, or
// every entry of a folder without such a marker — is foreign: the run refuses,
// naming the foreign entries, unless `overwrite` is set; then the foreign
// entries are kept (moved into the new folder), and the run refuses if one of
// them has the name of an entry it writes. Nothing the run did not write is
// ever deleted.
//
// Replacing. Siblings of DIR in its parent, NAME = DIR's name, RUN = run id:
//   1. The run writes the new folder as .NAME.tmp-RUN/, holding the lock file
//      .obslam-staging for as long as the run lives; the marker goes in last.
//   2. Holding the lock .NAME.lock: DIR is checked again (another process may
//      have replaced it meanwhile: the run then refuses, saying so, and keeps
//      the other's output), renamed to .NAME.old-RUN, .NAME.tmp-RUN renamed to
//      DIR, the foreign entries kept moved from .NAME.old-RUN into DIR, and
//      the entries of .NAME.old-RUN that its marker lists deleted.
// Recovery. Before it checks DIR (at Prepare and again at Commit, holding the
// lock), a run repairs what killed runs left next to DIR, and reports each
// repair through `notice`:
//   - .NAME.tmp-* whose .obslam-staging no live process holds (killed while
//     writing): deleted;
//   - .NAME.old-* (killed between the renames of step 2) with DIR missing:
//     renamed back to DIR (the folder as it was before the killed run);
//   - .NAME.old-* with DIR present (killed after DIR was in place): the
//     entries its marker lists deleted, the rest moved into DIR (or, if one
//     has the name of an entry of DIR, left there and reported).

#include <functional>
#include <string>
#include <vector>

#include "obslam/core/status.h"

namespace obslam {

inline constexpr char kOutputMarkerFile[] = "obslam-output.txt";

// The points of Commit after which a kill leaves a state that recovery
// repairs; for tests that kill a run there.
enum class ReplaceStep {
  kStagingWritten,  // .NAME.tmp-RUN complete, DIR untouched
  kMovedAside,      // DIR renamed to .NAME.old-RUN, DIR missing
  kInPlace,         // the new folder is DIR; .NAME.old-RUN still there
  kDone,
};

struct OutputFolderOptions {
  std::string command;               // "simulate", "refine", ...: the kind of output
  bool overwrite = false;            // keep foreign entries instead of refusing
  std::vector<std::string> inputs;   // files and folders the run reads
  std::function<void(const std::string&)> notice;  // recoveries, kept entries
  std::function<void(ReplaceStep)> after_step;     // tests only
};

class OutputFolder {
 public:
  // Checks that `dir` may be written (recovering leftovers of killed runs
  // first), so that a run can refuse before its work rather than after.
  static StatusOr<OutputFolder> Prepare(const std::string& dir, OutputFolderOptions options);

  // Writes the folder: `write` fills the staging folder it is given (a new
  // empty directory); then DIR is checked again and replaced as above. On any
  // error nothing of the run is left and DIR is as it was.
  Status Commit(const std::function<Status(const std::string& staging)>& write);

  const std::string& dir() const { return dir_; }

 private:
  OutputFolder() = default;
  std::string dir_;       // as the user gave it, for messages
  std::string target_;    // absolute, normalised
  OutputFolderOptions options_;
  std::string seen_run_;  // DIR's marker run id at Prepare ("" if none)
};

// Prepare and Commit in one call.
Status WriteOutputFolder(const std::string& dir, OutputFolderOptions options,
                         const std::function<Status(const std::string& staging)>& write);

}  // namespace obslam

#endif  // OBSLAM_CORE_OUTPUT_FOLDER_H_
