#include "obslam/core/output_folder.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <random>
#include <set>

#include "file_lock.h"
#include "obslam/core/file_io.h"
#include "output_marker.h"
#include "regular_file.h"

namespace obslam {

namespace {

namespace fs = std::filesystem;
using internal::FileLock;
using internal::NameList;
using internal::OutputMarker;

constexpr char kStagingLock[] = ".obslam-staging";
constexpr char kTmpTag[] = ".tmp-";
constexpr char kOldTag[] = ".old-";

std::string NewRunId() {
  std::random_device rd;
  const unsigned long long id = (static_cast<unsigned long long>(rd()) << 32) ^ rd();
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", id);
  return text;
}

// DIR and its siblings.
struct Place {
  fs::path target;  // absolute, normalised
  std::string shown;  // DIR as the user gave it, without trailing '/'
  fs::path Sibling(const char* tag, const std::string& run) const {
    return target.parent_path() / ("." + target.filename().string() + tag + run);
  }
  fs::path Lock() const { return target.parent_path() / ("." + target.filename().string() + ".lock"); }
  // A sibling as the user would write it.
  std::string Shown(const fs::path& sibling) const {
    return (fs::path(shown).parent_path() / sibling.filename()).string();
  }
};

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(p, ec));
}

std::uint64_t FolderBytes(const fs::path& dir) {
  std::uint64_t bytes = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec)) bytes += it->file_size(ec);
  }
  return bytes;
}

// What DIR holds, from the point of view of a run of `command`.
struct Contents {
  bool exists = false;
  std::optional<OutputMarker> marker;  // a valid marker, of any command
  std::string marker_error;
  std::set<std::string> owned;         // unchanged entries of a same-command marker
  std::vector<std::string> foreign;    // the top-most entries not owned
};

Contents Inspect(const fs::path& target, const std::string& command) {
  Contents c;
  c.exists = Exists(target);
  if (!c.exists) return c;
  StatusOr<std::optional<OutputMarker>> marker = internal::ReadMarker(target.string());
  if (!marker.ok()) {
    c.marker_error = marker.status().message();
  } else {
    c.marker = marker.value();
  }
  std::set<std::string> skip;
  if (c.marker && c.marker->command == command) {
    c.owned = internal::UnchangedEntries(target.string(), *c.marker);
    skip.insert(kOutputMarkerFile);
  }
  c.foreign = internal::ListEntries(target.string(), &c.owned, skip);
  return c;
}

// Why DIR may not be written with these contents, or OK. With `staging`
// (at Commit, overwrite set), foreign entries may stay unless the run writes
// an entry of the same name.
Status CheckContents(const Place& place, const Contents& c, const OutputFolderOptions& o,
                     const fs::path* staging) {
  if (!c.exists || c.foreign.empty()) return Status::Ok();
  const std::string& dir = place.shown;
  const std::string cmd = "`obslam " + o.command + "`";
  if (c.marker && c.marker->command != o.command) {
    return Status::Error(dir + ": holds the output of `obslam " + c.marker->command + "`, not of " + cmd +
                         " (" + kOutputMarkerFile + "); not replacing it: choose another --out");
  }
  if (!o.overwrite) {
    std::string why;
    if (c.marker) {
      why = "it holds entries " + cmd + " did not write (or that changed since): " + NameList(c.foreign) +
            "; move them away, or give --overwrite to keep them in the new folder";
    } else {
      why = "it is not an output folder of " + cmd + " (" +
            (c.marker_error.empty() ? std::string("no ") + kOutputMarkerFile : c.marker_error) +
            ") and holds " + NameList(c.foreign) +
            "; choose another --out (a new or empty folder), or give --overwrite to write into it keeping "
            "these (a folder written by an obslam without " + kOutputMarkerFile + " must be deleted by hand)";
    }
    return Status::Error(dir + ": not replacing it: " + why);
  }
  if (staging == nullptr) return Status::Ok();
  std::vector<std::string> taken;
  for (const std::string& f : c.foreign) {
    const std::string rel = f.back() == '/' ? f.substr(0, f.size() - 1) : f;
    if (Exists(*staging / rel)) taken.push_back(f);
  }
  if (taken.empty()) return Status::Ok();
  return Status::Error(dir + ": not writing it: " + NameList(taken) + " in it " +
                       (taken.size() == 1 ? "was" : "were") + " not written by " + cmd +
                       " and would be overwritten; choose another --out");
}

// Whether `inner` is `outer` or lies inside it (both absolute, canonical).
bool Within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

Status CheckPlace(const Place& place, const OutputFolderOptions& o) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(place.target, ec);
  if (fs::is_symlink(st)) {
    return Status::Error(place.shown + ": is a symbolic link; give the folder it points to as --out");
  }
  if (fs::exists(st) && !fs::is_directory(st)) return Status::Error(place.shown + ": exists and is not a directory");
  const fs::path target = fs::weakly_canonical(place.target, ec);
  for (const std::string& input : o.inputs) {
    if (input.empty() || !internal::PathExists(input)) continue;
    const fs::path in = fs::weakly_canonical(fs::absolute(input, ec), ec);
    if (!ec && Within(in, target)) {
      return Status::Error(place.shown + ": holds the input " + input +
                           "; the output must go to another folder (it would replace the input)");
    }
  }
  return Status::Ok();
}

// Entries of an .old-* folder: what its marker lists (obslam wrote it) is
// deleted, the rest moved into DIR where the name is free.
void DisposeOld(const Place& place, const fs::path& old, const OutputFolderOptions& o, bool killed_run) {
  StatusOr<std::optional<OutputMarker>> marker = internal::ReadMarker(old.string());
  const bool marked = marker.ok() && marker.value().has_value();
  const std::set<std::string> owned =
      marked ? internal::UnchangedEntries(old.string(), *marker.value()) : std::set<std::string>();
  std::set<std::string> skip;
  if (marked) skip.insert(kOutputMarkerFile);
  std::vector<std::string> kept, left;
  std::error_code ec;
  for (const std::string& f : internal::ListEntries(old.string(), &owned, skip)) {
    const std::string rel = f.back() == '/' ? f.substr(0, f.size() - 1) : f;
    const fs::path dest = place.target / rel;
    fs::create_directories(dest.parent_path(), ec);
    if (Exists(dest) || (fs::rename(old / rel, dest, ec), ec)) {
      left.push_back(f);
    } else {
      kept.push_back(f);
    }
  }
  std::vector<std::string> dirs;
  for (const std::string& e : owned) {
    if (e.back() == '/') {
      dirs.push_back(e);
    } else {
      fs::remove(old / e, ec);
    }
  }
  if (marked) fs::remove(old / kOutputMarkerFile, ec);
  std::sort(dirs.begin(), dirs.end(), [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  for (const std::string& d : dirs) fs::remove(old / d, ec);  // only if empty
  fs::remove(old, ec);
  if (!o.notice) return;
  if (killed_run) {
    o.notice("finished replacing " + place.shown + " for a run that was killed after putting its output in place: " +
             "removed the previous output " + place.Shown(old));
  }
  if (!kept.empty()) o.notice("kept in " + place.shown + " what obslam did not write: " + NameList(kept));
  if (Exists(old)) {
    o.notice("left " + place.Shown(old) + ": it holds " + NameList(left) + ", not written by obslam, whose names are " +
             "taken in " + place.shown + "; move them yourself");
  }
}

// Repairs what killed runs left next to DIR (output_folder.h, Recovery). The
// caller holds the lock of DIR; `own_run` is the caller's staging.
void Recover(const Place& place, const OutputFolderOptions& o, const std::string& own_run) {
  const std::string prefix = "." + place.target.filename().string();
  std::vector<fs::path> olds, tmps;
  std::error_code ec;
  for (fs::directory_iterator it(place.target.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix + kOldTag, 0) == 0) olds.push_back(it->path());
    if (name.rfind(prefix + kTmpTag, 0) == 0 && name != prefix + kTmpTag + own_run) tmps.push_back(it->path());
  }
  std::sort(olds.begin(), olds.end());
  for (const fs::path& old : olds) {
    if (!fs::is_directory(fs::symlink_status(old, ec))) continue;
    if (!Exists(place.target)) {
      fs::rename(old, place.target, ec);
      if (!ec && o.notice) {
        o.notice("restored " + place.shown + " from " + place.Shown(old) + " (a run was killed while replacing it)");
      }
      continue;
    }
    DisposeOld(place, old, o, /*killed_run=*/true);
  }
  for (const fs::path& tmp : tmps) {
    if (!fs::is_directory(fs::symlink_status(tmp, ec))) continue;
    const fs::path lock = tmp / kStagingLock;
    // A run releases its staging lock only holding the lock of DIR, just
    // before the renames: then its marker is complete and names its run.
    const std::string run = tmp.filename().string().substr(prefix.size() + std::string(kTmpTag).size());
    StatusOr<std::optional<OutputMarker>> marker = internal::ReadMarker(tmp.string());
    const bool complete = marker.ok() && marker.value() && marker.value()->run == run;
    if (Exists(lock) || complete) {
      if (Exists(lock) && FileLock::IsHeld(lock.string())) continue;  // a live run is writing it
      const std::uint64_t bytes = FolderBytes(tmp);
      fs::remove_all(tmp, ec);
      if (o.notice) {
        o.notice("removed " + place.Shown(tmp) + ", the unfinished output of a killed run (" +
                 internal::ByteSizeText(bytes) + ")");
      }
    } else if (fs::is_empty(tmp, ec)) {
      fs::remove(tmp, ec);
    } else if (o.notice) {
      o.notice("left " + place.Shown(tmp) + ": it may be the unfinished output of a killed run of an older " +
               "obslam; delete it if so");
    }
  }
}

void Step(const OutputFolderOptions& o, ReplaceStep step) {
  if (o.after_step) o.after_step(step);
}

}  // namespace

StatusOr<OutputFolder> OutputFolder::Prepare(const std::string& dir, OutputFolderOptions options) {
  OutputFolder folder;
  folder.dir_ = dir;
  while (folder.dir_.size() > 1 && folder.dir_.back() == '/') folder.dir_.pop_back();
  std::error_code ec;
  fs::path target = fs::absolute(dir, ec).lexically_normal();
  if (!ec && !target.has_filename()) target = target.parent_path();  // "out/" -> "out"
  if (dir.empty() || ec || target.filename().empty() || target.filename() == ".." || target == target.root_path()) {
    return Status::Error(dir + ": not a usable folder path");
  }
  folder.target_ = target.string();
  folder.options_ = std::move(options);
  const Place place{target, folder.dir_};
  if (Status s = CheckPlace(place, folder.options_); !s.ok()) return s;
  if (fs::is_directory(target.parent_path(), ec)) {
    StatusOr<FileLock> lock = FileLock::Acquire(place.Lock().string());
    if (!lock.ok()) return Status::Error(folder.dir_ + ": cannot write here: " + lock.status().message());
    Recover(place, folder.options_, "");
  }
  const Contents contents = Inspect(target, folder.options_.command);
  if (contents.marker) folder.seen_run_ = contents.marker->run;
  if (Status s = CheckContents(place, contents, folder.options_, nullptr); !s.ok()) return s;
  return folder;
}

Status OutputFolder::Commit(const std::function<Status(const std::string& staging)>& write) {
  const Place place{fs::path(target_), dir_};
  const OutputFolderOptions& o = options_;
  if (Status s = EnsureDirectory(place.target.parent_path().string()); !s.ok()) return s;
  const std::string run = NewRunId();
  const fs::path staging = place.Sibling(kTmpTag, run);
  std::error_code ec;
  if (!fs::create_directory(staging, ec)) {
    return Status::Error(dir_ + ": cannot create the temporary folder " + staging.string() +
                         (ec ? ": " + ec.message() : ""));
  }
  StatusOr<FileLock> staging_lock = FileLock::Create((staging / kStagingLock).string());
  const auto discard = [&](const Status& why) {
    if (staging_lock.ok()) staging_lock.value().Release();
    fs::remove_all(staging, ec);
    return why;
  };
  if (!staging_lock.ok()) return discard(staging_lock.status());

  if (Status s = write(staging.string()); !s.ok()) {
    // Name the files as they would have been, not by the temporary folder.
    std::string why = s.message();
    for (std::size_t at; (at = why.find(staging.string())) != std::string::npos;) {
      why.replace(at, staging.string().size(), dir_);
    }
    return discard(Status::Error(dir_ + ": not written: " + why));
  }
  OutputMarker marker = internal::MarkerOfFolder(staging.string(), {kStagingLock, kOutputMarkerFile});
  marker.command = o.command;
  marker.run = run;
  marker.pid = static_cast<long long>(::getpid());
  if (Status s = WriteFileAtomically((staging / kOutputMarkerFile).string(), internal::MarkerText(marker)); !s.ok()) {
    return discard(Status::Error(dir_ + ": not written: " + s.message()));
  }
  Step(o, ReplaceStep::kStagingWritten);

  StatusOr<FileLock> lock = FileLock::Acquire(place.Lock().string());
  if (!lock.ok()) return discard(lock.status());
  Recover(place, o, run);
  if (Status s = CheckPlace(place, o); !s.ok()) return discard(s);
  const Contents contents = Inspect(place.target, o.command);
  if (contents.marker && contents.marker->run != seen_run_) {
    return discard(Status::Error(
        dir_ + ": another obslam process (`obslam " + contents.marker->command + "`, pid " +
        std::to_string(contents.marker->pid) + ") replaced this folder while this run was writing; its output is " +
        "kept and this run's discarded (run again to replace it)"));
  }
  if (Status s = CheckContents(place, contents, o, &staging); !s.ok()) return discard(s);

  staging_lock.value().Release();  // DIR must not hold the staging lock file
  const bool replacing = contents.exists;
  const fs::path old = place.Sibling(kOldTag, run);
  if (replacing) {
    fs::rename(place.target, old, ec);
    if (ec) return discard(Status::Error(dir_ + ": cannot move the existing folder aside: " + ec.message()));
    Step(o, ReplaceStep::kMovedAside);
  }
  fs::rename(staging, place.target, ec);
  if (ec) {
    const std::string reason = ec.message();
    if (replacing) fs::rename(old, place.target, ec);
    return discard(Status::Error(dir_ + ": cannot move the new folder into place: " + reason));
  }
  if (replacing) {
    Step(o, ReplaceStep::kInPlace);
    DisposeOld(place, old, o, /*killed_run=*/false);
  }
  Step(o, ReplaceStep::kDone);
  return Status::Ok();
}

Status WriteOutputFolder(const std::string& dir, OutputFolderOptions options,
                         const std::function<Status(const std::string& staging)>& write) {
  StatusOr<OutputFolder> folder = OutputFolder::Prepare(dir, std::move(options));
  if (!folder.ok()) return folder.status();
  return folder.value().Commit(write);
}

}  // namespace obslam
