#include "obslam/core/message_text.h"

#include <cstdio>

namespace obslam {

namespace {

// Length of the valid UTF-8 sequence of 2 to 4 bytes starting at text[i]
// (no overlong forms, no surrogates, at most U+10FFFF), or 0.
std::size_t Utf8Length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  std::size_t length = 0;
  unsigned char min2 = 0x80, max2 = 0xBF;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) min2 = 0xA0;
    if (lead == 0xED) max2 = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) min2 = 0x90;
    if (lead == 0xF4) max2 = 0x8F;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  if (byte(i + 1) < min2 || byte(i + 1) > max2) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return length;
}

// Appends the escaped text[begin, end), not splitting a character.
void Append(std::string_view text, std::size_t end, bool keep_newlines, std::string* out) {
  for (std::size_t i = 0; i < end;) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if ((c >= 0x20 && c < 0x7F) || (keep_newlines && (c == '\n' || c == '\t'))) {
      out->push_back(static_cast<char>(c));
      ++i;
    } else if (const std::size_t n = c >= 0x80 ? Utf8Length(text, i) : 0; n > 0) {
      if (i + n > end) return;
      out->append(text.substr(i, n));
      i += n;
    } else {
      char hex[5];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      out->append(hex);
      ++i;
    }
  }
}

}  // namespace

std::string EscapeForMessage(std::string_view text, bool keep_newlines) {
  std::string out;
  out.reserve(text.size());
  Append(text, text.size(), keep_newlines, &out);
  return out;
}

std::string CutForMessage(std::string_view text, std::size_t max_bytes) {
  std::string out;
  const bool cut = text.size() > max_bytes;
  Append(text, cut ? max_bytes : text.size(), /*keep_newlines=*/false, &out);
  if (cut) out.append("...");
  return out;
}

std::string QuoteForMessage(std::string_view text, std::size_t max_bytes) {
  return "'" + CutForMessage(text, max_bytes) + "'";
}

}  // namespace obslam
