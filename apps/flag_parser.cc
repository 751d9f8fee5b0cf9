#include "flag_parser.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>

#include <gflags/gflags.h>

#include "flags.h"
#include "obslam/core/message_text.h"

namespace obslam::apps {

namespace {

bool IsBoolWord(const std::string& v) {
  for (const char* w : {"true", "false", "1", "0", "yes", "no", "t", "f", "y", "n"}) {
    if (v == w) return true;
  }
  return false;
}

// Whether `arg` reads as a number ("-1", "-.5", "1e3"), not as a flag.
bool LooksNumeric(const std::string& arg) {
  char* end = nullptr;
  errno = 0;
  std::strtod(arg.c_str(), &end);
  return end != arg.c_str() && *end == '\0';
}

std::string Quoted(const std::string& value) { return QuoteForMessage(value, 60); }

}  // namespace

std::string RangeNumberText(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", v);
  std::string out = text;  // "1e+06" -> "1e6"
  const std::size_t e = out.find("e+");
  if (e != std::string::npos) out.erase(e + 1, out[e + 2] == '0' ? 2 : 1);
  return out;
}

namespace {

// The checked text of `value` for a flag of gflags type `type`, or an error.
std::string CheckType(const std::string& name, const std::string& type, const std::string& value, double* number) {
  const std::string flag = "--" + name;
  if (type == "string") return "";
  if (type == "bool") {
    return IsBoolWord(value) ? "" : flag + ": expected true or false, got " + Quoted(value);
  }
  char* end = nullptr;
  errno = 0;
  if (type == "double") {
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() || std::isspace(static_cast<unsigned char>(value[0]))) {
      return flag + ": expected a number, got " + Quoted(value);
    }
    if (!std::isfinite(v)) return flag + ": must be a finite number, got " + Quoted(value);
    *number = v;
    return "";
  }
  const long long v = std::strtoll(value.c_str(), &end, 10);
  const bool parsed = !value.empty() && end == value.c_str() + value.size() &&
                      !std::isspace(static_cast<unsigned char>(value[0]));
  long long lo = std::numeric_limits<long long>::min(), hi = std::numeric_limits<long long>::max();
  if (type == "int32") {
    lo = std::numeric_limits<int>::min();
    hi = std::numeric_limits<int>::max();
  } else if (type == "uint32" || type == "uint64") {
    lo = 0;
  }
  if (!parsed) return flag + ": expected an integer, got " + Quoted(value);
  if (errno == ERANGE || v < lo || v > hi) {
    return flag + ": integer out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
           Quoted(value);
  }
  *number = static_cast<double>(v);
  return "";
}

std::string CheckRange(const std::string& name, double v, const std::string& value) {
  for (const FlagRange& r : FlagRanges()) {
    if (name != r.name) continue;
    const bool above_min = r.min_open ? v > r.min : v >= r.min;
    const bool below_max = r.max_open ? v < r.max : v <= r.max;
    if (above_min && below_max) return "";
    return "--" + name + ": must lie in " + (r.min_open ? "(" : "[") + RangeNumberText(r.min) + ", " + RangeNumberText(r.max) +
           (r.max_open ? ")" : "]") + (r.unit[0] != '\0' ? std::string(" ") + r.unit : "") + ", got " +
           CutForMessage(value, 60) + " (" + r.meaning + ")";
  }
  return "";
}

bool Accepts(const Command& c, const std::string& name) {
  for (const char* f : c.flags) {
    if (name == f) return true;
  }
  return false;
}

}  // namespace

ParsedArguments ParseCommandArguments(const Command& command, int argc, char** argv, int first) {
  ParsedArguments result;
  const std::string cmd = std::string("obslam ") + command.name;
  std::set<std::string> given;
  std::string previous_bool;  // a bool flag given without a value just before
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h" || arg == "-help") {
      result.help = true;
      return result;
    }
    if (arg.size() < 2 || arg[0] != '-' || LooksNumeric(arg)) {
      result.error = "unexpected argument " + Quoted(arg);
      if (!previous_bool.empty() && IsBoolWord(arg)) {
        result.error += " (a bool flag takes no separate value: write --" + previous_bool + "=" + arg + ")";
      } else if (LooksNumeric(arg)) {
        result.error += " (a value follows its flag: --flag=" + arg + " or --flag " + arg + ")";
      }
      return result;
    }
    previous_bool.clear();
    const std::string body = arg.substr(arg[1] == '-' ? 2 : 1);
    const std::size_t equals = body.find('=');
    std::string name = body.substr(0, equals);
    std::string value;
    bool has_value = equals != std::string::npos;
    if (has_value) value = body.substr(equals + 1);
    gflags::CommandLineFlagInfo info;
    bool known = Accepts(command, name) && gflags::GetCommandLineFlagInfo(name.c_str(), &info);
    if (!known && !has_value && name.rfind("no", 0) == 0 && Accepts(command, name.substr(2)) &&
        gflags::GetCommandLineFlagInfo(name.substr(2).c_str(), &info) && info.type == "bool") {
      name = name.substr(2);  // --noquiet
      known = true;
      has_value = true;
      value = "false";
    }
    if (!known) {
      result.error = cmd + " has no flag --" + CutForMessage(name, 60) + " (obslam help " + command.name +
                     " lists its flags)";
      return result;
    }
    if (!given.insert(name).second) {
      result.error = "--" + name + " given twice";
      return result;
    }
    if (!has_value && info.type == "bool") {
      value = "true";
      previous_bool = name;
    } else if (!has_value) {
      // A flag after a flag is a missing value, not the value; a string value
      // that starts with '-' is written --name=-value.
      if (i + 1 >= argc || (argv[i + 1][0] == '-' && !LooksNumeric(argv[i + 1]))) {
        result.error = "--" + name + " needs a value (--" + name + "=VALUE)";
        return result;
      }
      value = argv[++i];
    }
    double number = 0.0;
    std::string error = CheckType(name, info.type, value, &number);
    if (error.empty() && info.type != "string" && info.type != "bool") error = CheckRange(name, number, value);
    if (error.empty() && gflags::SetCommandLineOption(name.c_str(), value.c_str()).empty()) {
      error = "--" + name + ": invalid value " + Quoted(value);
    }
    if (!error.empty()) {
      result.error = error;
      return result;
    }
  }
  return result;
}

}  // namespace obslam::apps
