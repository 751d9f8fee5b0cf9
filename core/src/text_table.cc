#include "obslam/core/text_table.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace obslam {

namespace {
bool LooksNumeric(const std::string& s) {
  if (s.empty()) return false;
  const char c = s[0];
  return std::isdigit(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '+' || c == '.';
}
}  // namespace

std::string TextTable::Render(const std::string& indent) const {
  std::vector<std::size_t> width(header_.size(), 0);
  const auto measure = [&width](const std::vector<std::string>& row) {
    for (std::size_t i = 0; i < row.size() && i < width.size(); ++i) {
      width[i] = std::max(width[i], row[i].size());
    }
  };
  measure(header_);
  for (const auto& r : rows_) measure(r);
  const auto render_row = [&](const std::vector<std::string>& row, bool header) {
    std::string line = indent;
    for (std::size_t i = 0; i < width.size(); ++i) {
      const std::string cell = i < row.size() ? row[i] : "";
      const std::string pad(width[i] - std::min(width[i], cell.size()), ' ');
      const bool right = !header && i > 0 && LooksNumeric(cell);
      line += right ? pad + cell : cell + (i + 1 < width.size() ? pad : "");
      if (i + 1 < width.size()) line += "  ";
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    return line + "\n";
  };
  std::string out = render_row(header_, true);
  for (const auto& r : rows_) out += render_row(r, false);
  return out;
}

std::string FormatG(double value, int significant) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", significant, value);
  return buf;
}

std::string FormatF(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  return buf;
}

std::string FormatVector(const Eigen::Vector3d& v, int significant) {
  return "[" + FormatG(v.x(), significant) + ", " + FormatG(v.y(), significant) + ", " + FormatG(v.z(), significant) +
         "]";
}

}  // namespace obslam
