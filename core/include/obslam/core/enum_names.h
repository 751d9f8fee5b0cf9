#ifndef OBSLAM_CORE_ENUM_NAMES_H_
#define OBSLAM_CORE_ENUM_NAMES_H_

// Names of enumerators for command-line flags, files and reports: a constant
// table {value, "name"} per enum, looked up both ways.

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

namespace obslam {

template <typename Enum, std::size_t N>
bool LookupEnumName(std::string_view text, const std::pair<Enum, const char*> (&names)[N], Enum* out) {
  for (const auto& [value, name] : names) {
    if (text == name) {
      *out = value;
      return true;
    }
  }
  return false;
}

template <typename Enum, std::size_t N>
std::string EnumName(Enum value, const std::pair<Enum, const char*> (&names)[N]) {
  for (const auto& [v, name] : names) {
    if (v == value) return name;
  }
  return "?";
}

}  // namespace obslam

#endif  // OBSLAM_CORE_ENUM_NAMES_H_
