#ifndef OBSLAM_APPS_FLAG_PARSER_H_
#define OBSLAM_APPS_FLAG_PARSER_H_

// The arguments of `obslam <command> ...`, parsed into the command's gflags
// (flags.cc) in obslam's words instead of gflags' own parser:
//   --name=value, or --name value: the next argument is the value, also a
//     negative number (--seed -1, --landmark_window_s -0.5), but not another
//     flag (a string value starting with '-' is written --name=-value);
//   --name, --noname, --name=true|false|1|0|yes|no for bool flags (a bool
//     flag never takes the next argument);
//   one leading dash is accepted for two (-quiet).
// Every value is checked for its flag's type before it is set: integers in
// the type's range, doubles finite, bools by the words above; then numeric
// flags against their ranges (flags.cc, FlagRanges). Flags the command does
// not take, flags given twice, missing values and stray arguments are errors.
// Every error is a usage error (exit status 2) naming the flag, with the value
// quoted and escaped (message_text.h).

#include <string>

#include "commands.h"

namespace obslam::apps {

struct ParsedArguments {
  bool help = false;  // --help, -h or -help was given
  std::string error;  // empty when the arguments are valid and set
};

// "1e6", "0.5": a range bound as messages and help print it.
std::string RangeNumberText(double v);

// argv[first..argc) are the command's arguments.
ParsedArguments ParseCommandArguments(const Command& command, int argc, char** argv, int first);

}  // namespace obslam::apps

#endif  // OBSLAM_APPS_FLAG_PARSER_H_
