#include "obslam/diagnostics/state_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace obslam {

namespace {
constexpr const char* kBlockNames[5] = {"dp", "dv", "psi", "dba", "dbg"};
constexpr const char* kAxisNames[3] = {"x", "y", "z"};

std::string FormatCoefficient(double c) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", c);
  return buf;
}
}  // namespace

std::string StateLayout::VehicleBlockName(int k, int block) const {
  const std::string name = kBlockNames[block];
  return vehicle_states == 1 ? name : "x" + std::to_string(k) + "." + name;
}

std::string StateLayout::ColumnName(int column) const {
  const int dim = vehicle_dim();
  const int vehicle_columns = dim * vehicle_states;
  if (column < vehicle_columns) {
    return VehicleBlockName(column / dim, (column % dim) / 3) + "_" + kAxisNames[column % 3];
  }
  const int l = (column - vehicle_columns) / 3;
  return LandmarkName(l) + "_" + kAxisNames[(column - vehicle_columns) % 3];
}

std::string FormatCombination(const std::vector<std::string>& names,
                              const std::vector<double>& coefficients) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double c = coefficients[i];
    const double a = std::abs(c);
    std::string term = std::abs(a - 1.0) < 5e-4 ? names[i] : FormatCoefficient(a) + " " + names[i];
    if (i == 0) {
      out = (c < 0.0 ? "-" : "") + term;
    } else {
      out += (c < 0.0 ? " - " : " + ") + term;
    }
  }
  return out;
}

std::string DescribeDirection(const StateLayout& layout, const Eigen::VectorXd& v, int max_terms) {
  return DescribeDirection([&layout](int column) { return layout.ColumnName(column); }, v, max_terms);
}

std::string DescribeDirection(const ColumnNamer& column_name, const Eigen::VectorXd& v, int max_terms) {
  Eigen::Index imax = 0;
  const double vmax = v.cwiseAbs().maxCoeff(&imax);
  if (!(vmax > 0.0)) return "0";
  const Eigen::VectorXd u = v / v[imax];
  std::vector<int> order(static_cast<std::size_t>(v.size()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&u](int a, int b) { return std::abs(u[a]) > std::abs(u[b]); });
  std::vector<std::string> names;
  std::vector<double> coefficients;
  int significant = 0;
  for (int i : order) {
    if (std::abs(u[i]) < 1e-3) break;
    ++significant;
    if (static_cast<int>(names.size()) < max_terms) {
      names.push_back(column_name(i));
      coefficients.push_back(u[i]);
    }
  }
  std::string text = FormatCombination(names, coefficients);
  if (significant > max_terms) text += " + ... (" + std::to_string(significant) + " components)";
  return text;
}

}  // namespace obslam
