#include "yaml_fields.h"

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "obslam/core/message_text.h"
#include "regular_file.h"

namespace obslam::internal {

namespace {
constexpr std::size_t kMaxYamlBytes = 16u << 20;
constexpr int kMaxFlowDepth = 64;
// Keys are short names; an unknown key is shown cut to this length.
constexpr std::size_t kMaxKeyBytes = 40;

std::string Describe(const YAML::Node& node) {
  if (node.IsScalar()) return QuoteForMessage(node.Scalar());
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

// Deepest nesting of flow collections ([ and {) outside quoted scalars and
// comments, and of block indentation in units of one space.
bool NestingWithinLimit(const std::string& text) {
  int depth = 0;
  char quote = 0;
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      comment = false;
      continue;
    }
    if (comment) continue;
    if (quote != 0) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t')) {
      comment = true;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxFlowDepth) return false;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return true;
}
}  // namespace

StatusOr<std::string> ReadTextFile(const std::string& path) {
  return ReadRegularFile(path, kMaxYamlBytes);
}

std::string ResolvePath(const std::string& directory, const std::string& path) {
  if (path.empty() || path[0] == '/' || directory.empty()) return path;
  return (std::filesystem::path(directory) / path).string();
}

StatusOr<YAML::Node> ParseYaml(const std::string& text, const std::string& source) {
  if (text.size() > kMaxYamlBytes) return Status::Error(source + ": larger than 16 MiB");
  if (!NestingWithinLimit(text)) {
    return Status::Error(source + ": nested deeper than " + std::to_string(kMaxFlowDepth) +
                         " levels");
  }
  try {
    YAML::Node root = YAML::Load(text);
    return root;
  } catch (const YAML::Exception& e) {
    std::ostringstream msg;
    msg << source;
    if (!e.mark.is_null()) msg << ":" << e.mark.line + 1 << ":" << e.mark.column + 1;
    msg << ": not valid YAML: " << e.msg;
    return Status::Error(msg.str());
  }
}

void YamlFields::Fail(const YAML::Node& at, const std::string& path,
                      const std::string& message) const {
  std::ostringstream msg;
  msg << source_;
  const YAML::Mark mark = at.IsDefined() ? at.Mark() : YAML::Mark::null_mark();
  if (!mark.is_null()) msg << ":" << mark.line + 1 << ":" << mark.column + 1;
  msg << ": " << (path.empty() ? "document" : path) << ": " << message;
  throw YamlFieldError(msg.str());
}

void YamlFields::RequireMap(const YAML::Node& node, const std::string& path) const {
  if (!node.IsMap()) Fail(node, path, "expected a map, got " + Describe(node));
}

void YamlFields::RequireSequence(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence()) Fail(node, path, "expected a list, got " + Describe(node));
}

void YamlFields::CheckKeys(const YAML::Node& map, const std::string& path,
                           std::initializer_list<const char*> allowed) const {
  RequireMap(map, path);
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) Fail(kv.first, path, "keys must be plain names");
    const std::string key = EscapeForMessage(kv.first.Scalar().substr(0, kMaxKeyBytes));
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      Fail(kv.first, Join(path, key), "unknown key (allowed: " + list + ")");
    }
    if (!seen.insert(key).second) Fail(kv.first, Join(path, key), "key given twice");
  }
}

YAML::Node YamlFields::Required(const YAML::Node& map, const std::string& path,
                                const char* key) const {
  RequireMap(map, path);
  YAML::Node value = map[key];
  if (!value.IsDefined() || value.IsNull()) Fail(map, Join(path, key), "missing required key");
  return value;
}

bool YamlFields::Has(const YAML::Node& map, const char* key) {
  if (!map.IsMap()) return false;
  const YAML::Node value = map[key];
  return value.IsDefined() && !value.IsNull();
}

double YamlFields::Double(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) Fail(node, path, "expected a number, got " + Describe(node));
  const std::string& s = node.Scalar();
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size()) Fail(node, path, "expected a number, got " + QuoteForMessage(s));
  if (!std::isfinite(value)) Fail(node, path, "must be finite, got " + QuoteForMessage(s));
  return value;
}

double YamlFields::Positive(const YAML::Node& node, const std::string& path) const {
  const double v = Double(node, path);
  if (!(v > 0.0)) Fail(node, path, "must be positive, got " + CutForMessage(node.Scalar()));
  return v;
}

double YamlFields::NonNegative(const YAML::Node& node, const std::string& path) const {
  const double v = Double(node, path);
  if (v < 0.0) Fail(node, path, "must not be negative, got " + CutForMessage(node.Scalar()));
  return v;
}

int YamlFields::Int(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) Fail(node, path, "expected an integer, got " + Describe(node));
  const std::string& s = node.Scalar();
  std::size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size()) Fail(node, path, "expected an integer, got " + QuoteForMessage(s));
  if (value < -2147483647LL || value > 2147483647LL) Fail(node, path, "integer out of range");
  return static_cast<int>(value);
}

bool YamlFields::Bool(const YAML::Node& node, const std::string& path) const {
  if (node.IsScalar()) {
    const std::string& s = node.Scalar();
    if (s == "true" || s == "True" || s == "1") return true;
    if (s == "false" || s == "False" || s == "0") return false;
  }
  Fail(node, path, "expected true or false, got " + Describe(node));
}

std::string YamlFields::String(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) Fail(node, path, "expected a string, got " + Describe(node));
  return node.Scalar();
}

Eigen::Vector3d YamlFields::Vector3(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence() || node.size() != 3) {
    Fail(node, path, "expected a list of 3 numbers, got " + Describe(node));
  }
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) v[static_cast<int>(i)] = Double(node[i], Index(path, i));
  return v;
}

double YamlFields::InRange(const YAML::Node& node, const std::string& path, const PlausibleRange& range) const {
  const double v = range.min > 0.0 ? Positive(node, path) : range.min == 0.0 ? NonNegative(node, path) : Double(node, path);
  if (!range.Contains(v)) Fail(node, path, range.Outside(v));
  return v;
}

Eigen::Vector3d YamlFields::Vector3InRange(const YAML::Node& node, const std::string& path,
                                           const PlausibleRange& range) const {
  const Eigen::Vector3d v = Vector3(node, path);
  for (std::size_t i = 0; i < 3; ++i) {
    if (!range.Contains(v[static_cast<int>(i)])) Fail(node[i], Index(path, i), range.Outside(v[static_cast<int>(i)]));
  }
  return v;
}

}  // namespace obslam::internal
