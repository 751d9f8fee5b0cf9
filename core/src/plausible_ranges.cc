#include "obslam/core/plausible_ranges.h"

#include <charconv>

namespace obslam {

namespace {

// The shortest text that reads back as `v`, exponents without '+' and
// leading zeros ("1e8", "1e308", "2.5e-7", "10000").
std::string NumberText(double v) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), v);
  std::string out(text, result.ptr);
  const std::size_t e = out.find('e');
  if (e == std::string::npos) return out;
  std::size_t digits = e + 1;
  if (out[digits] == '+') {
    out.erase(digits, 1);
  } else if (out[digits] == '-') {
    ++digits;
  }
  while (digits + 1 < out.size() && out[digits] == '0') out.erase(digits, 1);
  return out;
}

}  // namespace

std::string PlausibleRange::Outside(double value) const {
  return NumberText(value) + " is outside the plausible range [" + NumberText(min) + ", " + NumberText(max) + "]" +
         (unit[0] != '\0' ? std::string(" ") + unit : "") + " of " + what;
}

}  // namespace obslam
