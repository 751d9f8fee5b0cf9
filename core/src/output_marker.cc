#include "output_marker.h"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "regular_file.h"

namespace obslam::internal {

namespace {

namespace fs = std::filesystem;

// A marker lists a few hundred entries; anything much larger is not one.
constexpr std::uint64_t kMaxMarkerBytes = 4u << 20;
constexpr long long kNanosecondsPerSecond = 1'000'000'000;

void Walk(const fs::path& root, const fs::path& relative, const std::set<std::string>* owned,
          const std::set<std::string>& skip, std::vector<std::string>* out) {
  std::error_code ec;
  std::vector<fs::directory_entry> entries;
  for (fs::directory_iterator it(root / relative, ec), end; !ec && it != end; it.increment(ec)) {
    entries.push_back(*it);
  }
  std::sort(entries.begin(), entries.end(),
            [](const fs::directory_entry& a, const fs::directory_entry& b) { return a.path() < b.path(); });
  for (const fs::directory_entry& e : entries) {
    const std::string name = e.path().filename().string();
    if (relative.empty() && skip.count(name) > 0) continue;
    const bool is_dir = e.is_directory(ec) && !e.is_symlink(ec);
    const std::string rel = (relative / name).generic_string() + (is_dir ? "/" : "");
    const bool mine = owned != nullptr && owned->count(rel) > 0;
    if (owned == nullptr || !mine) out->push_back(rel);
    if (is_dir && (owned == nullptr || mine)) Walk(root, relative / name, owned, skip, out);
  }
}

bool IsHex(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
  });
}

bool IsCount(const std::string& s) {
  return !s.empty() && s.size() < 20 && s.find_first_not_of("0123456789") == std::string::npos;
}

// A relative path inside the folder: not absolute, no "." or ".." component.
bool IsInside(const std::string& rel) {
  if (rel.empty() || rel[0] == '/') return false;
  std::stringstream parts(rel);
  for (std::string part; std::getline(parts, part, '/');) {
    if (part == "." || part == "..") return false;
  }
  return true;
}

// Size and modification time of a regular file (not following a link).
bool Stamp(const std::string& path, FileStamp* stamp) {
  struct stat st{};
  if (::lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  stamp->size = static_cast<long long>(st.st_size);
  stamp->mtime_ns = static_cast<long long>(st.st_mtim.tv_sec) * kNanosecondsPerSecond + st.st_mtim.tv_nsec;
  return true;
}

}  // namespace

std::string MarkerText(const OutputMarker& marker) {
  std::string text =
      "# obslam output folder: `obslam " + marker.command +
      "` wrote the folders and files below. obslam\n"
      "# replaces this folder only with the output of the same command, and never deletes\n"
      "# anything not listed here (README: \"What --out replaces\").\n";
  text += "command " + marker.command + "\n";
  text += "run " + marker.run + "\n";
  text += "pid " + std::to_string(marker.pid) + "\n";
  for (const std::string& d : marker.dirs) text += "dir " + d + "\n";
  for (const auto& [path, stamp] : marker.files) {
    text += "file " + std::to_string(stamp.size) + " " + std::to_string(stamp.mtime_ns) + " " + path + "\n";
  }
  return text;
}

StatusOr<std::optional<OutputMarker>> ReadMarker(const std::string& dir) {
  const std::string path = (fs::path(dir) / kMarkerFile).string();
  if (!PathExists(path)) return std::optional<OutputMarker>();
  StatusOr<std::string> text = ReadRegularFile(path, kMaxMarkerBytes);
  if (!text.ok()) return text.status();
  OutputMarker marker;
  std::istringstream in(text.value());
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string key, value;
    fields >> key;
    bool valid = true;
    if (key == "command" || key == "run" || key == "pid") {
      fields >> value;
      std::string rest;
      valid = !value.empty() && !(fields >> rest);
    }
    if (!valid) {
    } else if (key == "command") {
      marker.command = value;
      valid = std::all_of(value.begin(), value.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == '_'; });
    } else if (key == "run") {
      marker.run = value;
      valid = IsHex(value);
    } else if (key == "pid") {
      valid = IsCount(value);
      if (valid) marker.pid = std::stoll(value);
    } else if (key == "dir") {
      std::getline(fields, value);
      if (!value.empty() && value[0] == ' ') value.erase(0, 1);
      valid = !value.empty() && value.back() == '/' && IsInside(value);
      marker.dirs.insert(value);
    } else if (key == "file") {
      std::string size, mtime;
      fields >> size >> mtime;
      std::getline(fields, value);
      if (!value.empty() && value[0] == ' ') value.erase(0, 1);
      valid = IsCount(size) && IsCount(mtime) && IsInside(value) && value.back() != '/';
      if (valid) marker.files[value] = FileStamp{std::stoll(size), std::stoll(mtime)};
    } else {
      valid = false;
    }
    if (!valid) {
      return Status::Error(path + ":" + std::to_string(number) + ": not a line of an obslam output marker");
    }
  }
  if (marker.command.empty() || marker.run.empty()) {
    return Status::Error(path + ": not an obslam output marker (no command or run line)");
  }
  return std::optional<OutputMarker>(std::move(marker));
}

OutputMarker MarkerOfFolder(const std::string& dir, const std::set<std::string>& skip) {
  OutputMarker marker;
  for (const std::string& rel : ListEntries(dir, nullptr, skip)) {
    FileStamp stamp;
    if (rel.back() == '/') {
      marker.dirs.insert(rel);
    } else if (Stamp((fs::path(dir) / rel).string(), &stamp)) {
      marker.files[rel] = stamp;
    } else {
      marker.files[rel] = FileStamp{-1, -1};  // a link or a special file: never unchanged
    }
  }
  return marker;
}

std::set<std::string> UnchangedEntries(const std::string& dir, const OutputMarker& marker) {
  std::set<std::string> unchanged;
  std::error_code ec;
  for (const std::string& d : marker.dirs) {
    const fs::path p = fs::path(dir) / d.substr(0, d.size() - 1);
    if (fs::is_directory(fs::symlink_status(p, ec))) unchanged.insert(d);
  }
  for (const auto& [rel, stamp] : marker.files) {
    FileStamp now;
    if (Stamp((fs::path(dir) / rel).string(), &now) && now == stamp) unchanged.insert(rel);
  }
  return unchanged;
}

std::vector<std::string> ListEntries(const std::string& dir, const std::set<std::string>* owned,
                                     const std::set<std::string>& skip) {
  std::vector<std::string> out;
  Walk(fs::path(dir), fs::path(), owned, skip, &out);
  return out;
}

std::string NameList(const std::vector<std::string>& names, std::size_t shown) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < shown; ++i) out += (i > 0 ? ", " : "") + names[i];
  if (names.size() > shown) out += " (and " + std::to_string(names.size() - shown) + " more)";
  return out;
}

}  // namespace obslam::internal
