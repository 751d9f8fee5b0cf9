#ifndef OBSLAM_CORE_TEXT_TABLE_H_
#define OBSLAM_CORE_TEXT_TABLE_H_

// A plain-text table for reports read by people: columns padded to their
// widest cell, the first column left-aligned, numbers right-aligned.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace obslam {

class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header) : header_(std::move(header)) {}
  void AddRow(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  // Rendered lines, each prefixed by `indent`, ending in '\n'.
  std::string Render(const std::string& indent = "  ") const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// printf-style "%.*g" / "%.*f" formatting without iostream state.
std::string FormatG(double value, int significant = 3);
std::string FormatF(double value, int decimals = 2);
// "[x, y, z]" with FormatG.
std::string FormatVector(const Eigen::Vector3d& v, int significant = 3);

}  // namespace obslam

#endif  // OBSLAM_CORE_TEXT_TABLE_H_
