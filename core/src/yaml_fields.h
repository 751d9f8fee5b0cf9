#ifndef OBSLAM_CORE_SRC_YAML_FIELDS_H_
#define OBSLAM_CORE_SRC_YAML_FIELDS_H_

// Validated access to the fields of a YAML document, for the scenario and
// dataset loaders. Every accessor either returns a valid value or throws
// YamlFieldError carrying "source:line:column: key.path: what is wrong"; the
// loaders catch it at their boundary and return a Status.

#include <initializer_list>
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "obslam/core/plausible_ranges.h"
#include "obslam/core/status.h"

namespace obslam::internal {

class YamlFieldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses YAML text, rejecting what yaml-cpp does not handle safely (nesting
// deeper than 64 levels, more than 16 MiB). Returns the root or an error.
StatusOr<YAML::Node> ParseYaml(const std::string& text, const std::string& source);

// Reads a whole regular file of at most 16 MiB (regular_file.h).
StatusOr<std::string> ReadTextFile(const std::string& path);

// A path a YAML file names, relative to the file's directory (absolute paths,
// and any path when the directory is empty, as they are).
std::string ResolvePath(const std::string& directory, const std::string& path);

class YamlFields {
 public:
  explicit YamlFields(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& path,
                         const std::string& message) const;

  void RequireMap(const YAML::Node& node, const std::string& path) const;
  void RequireSequence(const YAML::Node& node, const std::string& path) const;
  // Every key of `map` must be in `allowed`, and appear once.
  void CheckKeys(const YAML::Node& map, const std::string& path,
                 std::initializer_list<const char*> allowed) const;

  // The value under `key`; a missing key is an error.
  YAML::Node Required(const YAML::Node& map, const std::string& path, const char* key) const;
  static bool Has(const YAML::Node& map, const char* key);

  double Double(const YAML::Node& node, const std::string& path) const;  // finite
  double Positive(const YAML::Node& node, const std::string& path) const;
  double NonNegative(const YAML::Node& node, const std::string& path) const;
  int Int(const YAML::Node& node, const std::string& path) const;
  bool Bool(const YAML::Node& node, const std::string& path) const;
  std::string String(const YAML::Node& node, const std::string& path) const;
  Eigen::Vector3d Vector3(const YAML::Node& node, const std::string& path) const;
  // A number, or each of 3 numbers, within `range` (plausible_ranges.h); a
  // range of positive (non-negative) values first says "must be positive"
  // ("must not be negative").
  double InRange(const YAML::Node& node, const std::string& path, const PlausibleRange& range) const;
  Eigen::Vector3d Vector3InRange(const YAML::Node& node, const std::string& path,
                                 const PlausibleRange& range) const;

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string Index(const std::string& path, std::size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

 private:
  std::string source_;
};

}  // namespace obslam::internal

#endif  // OBSLAM_CORE_SRC_YAML_FIELDS_H_
