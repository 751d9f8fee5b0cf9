#ifndef OBSLAM_TESTS_FUZZ_UTILS_H_
#define OBSLAM_TESTS_FUZZ_UTILS_H_

// Random corruption of valid text files, for the randomised bad-input tests
// of the readers (tests/core/io_fuzz_test.cc) and of the command line
// (tests/apps/cli_fuzz_test.cc). Seeded: a seed gives the same edits.

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <random>
#include <string>

namespace obslam::testing {

// 1 to 4 random edits of `text`: delete, insert or replace characters,
// duplicate, swap or delete lines, truncate.
inline std::string Corrupt(std::string text, std::mt19937* rng) {
  static const std::string kAlphabet = "0123456789,.-+eE# \n\r\tx#nainf\xff";
  const int edits = 1 + static_cast<int>((*rng)() % 4);
  for (int e = 0; e < edits && !text.empty(); ++e) {
    const std::size_t at = (*rng)() % text.size();
    const std::size_t line_start =
        text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
    const std::size_t line_end = std::min(text.find('\n', at), text.size());
    const std::string line = text.substr(line_start, line_end - line_start) + "\n";
    switch ((*rng)() % 7) {
      case 0:
        text.erase(at, 1 + (*rng)() % 6);
        break;
      case 1:
        text.insert(at, 1, kAlphabet[(*rng)() % kAlphabet.size()]);
        break;
      case 2:
        text[at] = kAlphabet[(*rng)() % kAlphabet.size()];
        break;
      case 3:
        text.insert(line_start, line);
        break;   // duplicate the line
      case 4: {  // swap the line with the next one
        const std::size_t next_end = std::min(text.find('\n', line_end + 1), text.size());
        if (line_end >= text.size()) break;
        const std::string next = text.substr(line_end + 1, next_end - line_end - 1);
        text.replace(line_start, next_end - line_start,
                     next + "\n" + line.substr(0, line.size() - 1));
        break;
      }
      case 5:
        text.erase(line_start, std::min(line.size(), text.size() - line_start));
        break;
      default:
        text.resize(at);
        break;  // truncate
    }
  }
  return text;
}

// Corrupt's edits, and edits that a careless hand or another tool makes:
// a number replaced by an absurd or non-finite one, binary bytes (NUL,
// escape sequences, invalid UTF-8) inserted, a line made very long.
inline std::string CorruptHarder(std::string text, std::mt19937* rng) {
  static const char* const kNumbers[] = {"1e308", "-1e20", "nan", "-inf", "1e-400", "99999999999999999999",
                                         "-0",    "1e7",   "-100.5", "4611686018427387905", "0x10", "1,5"};
  static const std::string kBinary[] = {std::string(1, '\0'), "\x1b[2J", "\xff\xfe", "\x07", "\xc3",
                                        std::string(70000, '9')};
  if (text.empty() || (*rng)() % 3 == 0) return Corrupt(text, rng);
  const std::size_t at = (*rng)() % text.size();
  if ((*rng)() % 2 == 0) {
    // The number (digits, '.', '-', 'e') around `at`, replaced.
    const auto numeric = [&](std::size_t i) {
      const char c = text[i];
      return (c >= '0' && c <= '9') || c == '.' || c == '-' || c == 'e' || c == '+';
    };
    std::size_t begin = at, end = at;
    while (begin > 0 && numeric(begin - 1)) --begin;
    while (end < text.size() && numeric(end)) ++end;
    text.replace(begin, end - begin, kNumbers[(*rng)() % std::size(kNumbers)]);
  } else {
    text.insert(at, kBinary[(*rng)() % std::size(kBinary)]);
  }
  return text;
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_FUZZ_UTILS_H_
