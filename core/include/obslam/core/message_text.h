#ifndef OBSLAM_CORE_MESSAGE_TEXT_H_
#define OBSLAM_CORE_MESSAGE_TEXT_H_

// Text from users' files and command lines, made safe to print in a message.
// Bytes that are neither printable ASCII nor part of a valid UTF-8 sequence —
// control characters, binary garbage — are written as \xNN, so that a
// message never writes raw bytes to a terminal (escaping twice changes
// nothing); long text is cut, at a character boundary, and ends in "...".

#include <cstddef>
#include <string>
#include <string_view>

namespace obslam {

// Escapes as above; keep_newlines leaves '\n' and '\t' as they are (for
// messages of several lines).
std::string EscapeForMessage(std::string_view text, bool keep_newlines = false);

// `text` escaped, cut after `max_bytes` bytes of it ("..." marks the cut).
std::string CutForMessage(std::string_view text, std::size_t max_bytes = 40);
// "'text'", escaped and cut as CutForMessage.
std::string QuoteForMessage(std::string_view text, std::size_t max_bytes = 40);

}  // namespace obslam

#endif  // OBSLAM_CORE_MESSAGE_TEXT_H_
