#include "obslam/core/file_io.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <glog/logging.h>

namespace obslam {

Status WriteFileAtomically(const std::string& path, const std::string& contents) {
  std::random_device rd;
  const std::string tmp = path + ".tmp" + std::to_string(rd());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Status::Error(path + ": cannot create file");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      return Status::Error(path + ": write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    return Status::Error(path + ": cannot rename into place: " + ec.message());
  }
  return Status::Ok();
}

namespace {
namespace fs = std::filesystem;

// Attempts at finding an unused name for a temporary sibling directory.
constexpr int kMaxNameAttempts = 16;

// An unused path next to `target`: ".NAME<tag>NUMBER".
fs::path UnusedSibling(const fs::path& target, const std::string& tag) {
  std::random_device rd;
  fs::path candidate;
  for (int attempt = 0; attempt < kMaxNameAttempts; ++attempt) {
    candidate =
        target.parent_path() / ("." + target.filename().string() + tag + std::to_string(rd()));
    std::error_code ec;
    if (!fs::exists(candidate, ec) && !ec) break;
  }
  return candidate;
}

// Whether an existing `target` may be replaced: an empty directory or a
// folder holding `marker`. Returns an error saying why not otherwise.
Status CheckReplaceable(const fs::path& target, const std::string& dir, const std::string& marker) {
  std::error_code ec;
  if (!fs::exists(target, ec)) return Status::Ok();
  if (!fs::is_directory(target, ec)) return Status::Error(dir + ": exists and is not a directory");
  if (fs::is_empty(target, ec) || fs::exists(target / marker, ec)) return Status::Ok();
  return Status::Error(dir + ": exists and is not a folder obslam wrote (no " + marker +
                       "); not replacing it");
}

}  // namespace

Status ReplaceFolder(const std::string& dir, const std::string& marker,
                     const std::function<Status(const std::string& staging)>& write) {
  std::error_code ec;
  fs::path target = fs::absolute(dir, ec).lexically_normal();
  if (!ec && !target.has_filename()) target = target.parent_path();  // "out/" -> "out"
  if (ec || target.filename().empty() || target.filename() == "..") {
    return Status::Error(dir + ": not a usable folder path");
  }
  Status status = EnsureDirectory(target.parent_path().string());
  if (!status.ok()) return status;
  status = CheckReplaceable(target, dir, marker);
  if (!status.ok()) return status;

  const fs::path staging = UnusedSibling(target, ".tmp-");
  if (!fs::create_directory(staging, ec)) {
    return Status::Error(dir + ": cannot create the temporary folder " + staging.string() +
                         (ec ? ": " + ec.message() : ""));
  }
  status = write(staging.string());
  if (!status.ok()) {
    fs::remove_all(staging, ec);
    return Status::Error(dir + ": not written: " + status.message());
  }

  const bool replacing = fs::exists(target, ec);
  const fs::path old = replacing ? UnusedSibling(target, ".old-") : fs::path();
  if (replacing) {
    fs::rename(target, old, ec);
    if (ec) {
      const std::string reason = ec.message();
      fs::remove_all(staging, ec);
      return Status::Error(dir + ": cannot move the existing folder aside: " + reason);
    }
  }
  fs::rename(staging, target, ec);
  if (ec) {
    const std::string reason = ec.message();
    if (replacing) fs::rename(old, target, ec);
    fs::remove_all(staging, ec);
    return Status::Error(dir + ": cannot move the new folder into place: " + reason);
  }
  if (replacing) {
    fs::remove_all(old, ec);
    LOG_IF(WARNING, ec) << "could not delete the replaced folder " << old << ": "
                        << ec.message();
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

}  // namespace obslam
