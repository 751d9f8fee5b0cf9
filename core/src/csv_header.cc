#include "csv_header.h"

#include <algorithm>
#include <cctype>

namespace obslam::internal {

namespace {

// A header field split into its name and its unit (in [] or (), "" if none
// is stated; `has_unit` tells "[]" from no brackets).
struct Field {
  std::string name;
  std::string unit;
  bool has_unit = false;
};

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string Without(std::string s, const std::string& drop) {
  s.erase(std::remove_if(s.begin(), s.end(), [&](char c) { return drop.find(c) != std::string::npos; }), s.end());
  return s;
}

Field Parse(std::string_view text) {
  Field f;
  std::string s = Lower(text);
  const std::size_t open = s.find_first_of("[(");
  if (open != std::string::npos) {
    const char close = s[open] == '[' ? ']' : ')';
    const std::size_t end = s.find(close, open);
    f.has_unit = true;
    f.unit = Without(s.substr(open + 1, end == std::string::npos ? std::string::npos : end - open - 1), " ");
    s.erase(open);
  }
  f.name = Without(s, "# _-.");
  // "time_ns", "timestamp_ns": the unit as a suffix.
  for (const char* suffix : {"ns"}) {
    const std::string sfx = suffix;
    if (!f.has_unit && f.name.size() > sfx.size() + 1 && f.name.compare(f.name.size() - sfx.size(), sfx.size(), sfx) == 0 &&
        (f.name.rfind("time", 0) == 0 || f.name.rfind("stamp", 0) == 0)) {
      f.name.erase(f.name.size() - sfx.size());
      f.unit = sfx;
      f.has_unit = true;
    }
  }
  return f;
}

bool Matches(const ColumnNames& c, const std::string& name) {
  return std::find(c.spellings.begin(), c.spellings.end(), name) != c.spellings.end();
}

}  // namespace

std::vector<std::string> Spellings(const std::vector<std::string>& prefixes, const std::string& axis) {
  std::vector<std::string> out;
  for (const std::string& p : prefixes) out.push_back(p + axis);
  return out;
}

void CheckHeaderVariant(CsvReader* csv, const std::vector<ColumnNames>& columns, const std::string& order,
                        std::vector<std::string>* warnings) {
  const std::vector<std::string> names = csv->ReadHeaderNames();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Field f = Parse(names[i]);
    const ColumnNames& here = columns[i];
    if (!Matches(here, f.name)) {
      for (std::size_t j = 0; j < columns.size(); ++j) {
        if (Matches(columns[j], f.name)) {
          csv->FailColumn(i, "header names " + CsvReader::Quote(names[i]) + ", " + columns[j].quantity + "; column " +
                                 std::to_string(i + 1) + " is " + here.quantity + " (" + order + ")");
        }
      }
      if (warnings != nullptr) {
        warnings->push_back(csv->path() + ":" + std::to_string(csv->line()) + ": column " + std::to_string(i + 1) +
                            " (" + csv->columns()[i] + "): cannot place the header name " + CsvReader::Quote(names[i]) +
                            "; read by its position as " + here.quantity);
      }
      continue;
    }
    if (!f.has_unit) continue;
    const bool unitless = here.units.empty() && f.unit.empty();
    if (!unitless && std::find(here.units.begin(), here.units.end(), f.unit) == here.units.end()) {
      csv->FailColumn(i, "header " + CsvReader::Quote(names[i]) + " states the unit " + CsvReader::Quote(f.unit) +
                             "; " + here.quantity + " is " +
                             (here.units.empty() ? std::string("unitless") : "in " + here.units.front()));
    }
  }
}

}  // namespace obslam::internal
