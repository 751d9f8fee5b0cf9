#ifndef OBSLAM_TESTS_TEST_UTILS_H_
#define OBSLAM_TESTS_TEST_UTILS_H_

// Shared test helpers: numeric differentiation and matrix comparison that
// print both matrices on failure.

#include <cstdlib>
#include <functional>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>

namespace obslam::testing {

// Central-difference Jacobian of f at x (f: R^n -> R^m), step h.
inline Eigen::MatrixXd NumericJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                       const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x;
    Eigen::VectorXd xm = x;
    xp[i] += h;
    xm[i] -= h;
    J.col(i) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return J;
}

// |A - B|_max <= tol * max(1, |B|_max), printing both on failure.
inline ::testing::AssertionResult MatricesNear(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                               double tol) {
  if (A.rows() != B.rows() || A.cols() != B.cols()) {
    return ::testing::AssertionFailure() << "sizes differ: " << A.rows() << "x" << A.cols()
                                         << " vs " << B.rows() << "x" << B.cols();
  }
  const double scale = std::max(1.0, B.cwiseAbs().maxCoeff());
  const double err = (A - B).cwiseAbs().maxCoeff();
  if (err <= tol * scale) return ::testing::AssertionSuccess();
  Eigen::IOFormat fmt(6, 0, " ", "\n", "  [", "]");
  return ::testing::AssertionFailure() << "max |A - B| = " << err << " > " << tol * scale
                                       << "\nA =\n" << A.format(fmt) << "\nB =\n" << B.format(fmt)
                                       << "\nA - B =\n" << (A - B).format(fmt);
}

inline std::string SourcePath(const std::string& relative) {
  return std::string(OBSLAM_SOURCE_DIR) + "/" + relative;
}

// The shared reference data (../shared/data next to the checkout), or the
// directory named by OBSLAM_DATA_DIR.
inline std::string SharedDataPath(const std::string& relative) {
  const char* env = std::getenv("OBSLAM_DATA_DIR");
  const std::string root = env != nullptr ? env : std::string(OBSLAM_SOURCE_DIR) + "/../shared/data";
  return root + "/" + relative;
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_TEST_UTILS_H_
