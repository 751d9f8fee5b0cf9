#include "obslam/core/triangulation.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace obslam {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kMinParallaxFloorRad = 1e-4;
// Gauss-Newton stops when a step is below this fraction of the mean distance.
constexpr double kRelativeStepTolerance = 1e-12;

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

std::string Degrees(double rad) { return Number(rad * 180.0 / kPi) + " deg"; }

// In [0, pi], accurate at both ends.
double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// 1 - cos(t) without cancellation.
double OneMinusCos(double t) {
  const double s = std::sin(0.5 * t);
  return 2.0 * s * s;
}

// The rays with unit directions.
struct UnitRay {
  Eigen::Vector3d o_n;
  Eigen::Vector3d u_n;
};

Status CheckOptions(const TriangulationOptions& options) {
  if (!(options.min_parallax_rad >= kMinParallaxFloorRad && options.min_parallax_rad <= 0.5 * kPi)) {
    return Status::Error("options: min_parallax_rad must be in [1e-4, pi/2], got " +
                         Number(options.min_parallax_rad));
  }
  if (options.max_gauss_newton_iterations < 0) {
    return Status::Error("options: max_gauss_newton_iterations must be >= 0, got " +
                         std::to_string(options.max_gauss_newton_iterations));
  }
  return Status::Ok();
}

StatusOr<std::vector<UnitRay>> NormalizedRays(const std::vector<TriangulationRay>& rays) {
  if (rays.size() < 2) {
    return Status::Error("rays: triangulation needs at least 2 rays, got " + std::to_string(rays.size()));
  }
  std::vector<UnitRay> unit(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const TriangulationRay& ray = rays[i];
    if (!ray.o_n.allFinite() || !ray.u_n.allFinite()) {
      return Status::Error("ray " + std::to_string(i) + ": the centre and direction must be finite");
    }
    const double length = ray.u_n.norm();
    if (!(length > 0.0) || !std::isfinite(length)) {
      return Status::Error("ray " + std::to_string(i) + ": the direction has zero (or overflowing) length");
    }
    unit[i] = {ray.o_n, ray.u_n / length};
  }
  return unit;
}

// Largest angle between two rays: all pairs up to kExactParallaxMaxRays,
// else two sweeps (header).
double Parallax(const std::vector<UnitRay>& rays) {
  const std::size_t n = rays.size();
  double largest = 0.0;
  if (n <= static_cast<std::size_t>(kExactParallaxMaxRays)) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) largest = std::max(largest, AngleBetween(rays[i].u_n, rays[j].u_n));
    }
    return largest;
  }
  std::size_t farthest_from_first = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double angle = AngleBetween(rays[0].u_n, rays[i].u_n);
    if (angle > largest) {
      largest = angle;
      farthest_from_first = i;
    }
  }
  const Eigen::Vector3d& u_b = rays[farthest_from_first].u_n;
  for (const UnitRay& ray : rays) largest = std::max(largest, AngleBetween(u_b, ray.u_n));
  return largest;
}

// The linear point x0 (A x0 = sum_i P_i o_i, solved about the centroid of the
// centres for accuracy far from the origin) and lambda_min(A).
struct LinearPoint {
  Eigen::Vector3d m_n;
  double lambda_min;
};

LinearPoint SolveLinearPoint(const std::vector<UnitRay>& rays) {
  Eigen::Vector3d centroid_n = Eigen::Vector3d::Zero();
  for (const UnitRay& ray : rays) centroid_n += ray.o_n;
  centroid_n /= static_cast<double>(rays.size());
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const UnitRay& ray : rays) {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - ray.u_n * ray.u_n.transpose();
    A += P;
    b += P * (ray.o_n - centroid_n);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(A);
  const Eigen::Matrix3d& V = eigen.eigenvectors();
  const Eigen::Vector3d offset = V * (V.transpose() * b).cwiseQuotient(eigen.eigenvalues());
  return {centroid_n + offset, eigen.eigenvalues()(0)};
}

// E(x) = sum_i |e_i|^2, e_i = P_i d_i / |d_i|, d_i = x - o_i, with the
// Gauss-Newton normal equations H = sum J_i^T J_i, g = sum J_i^T e_i,
// J_i = P_i (I - dhat_i dhat_i^T) / |d_i|, and the smallest depth u_i . d_i.
// E is infinite at a camera centre.
struct AngularFit {
  double cost = std::numeric_limits<double>::infinity();
  double min_depth = -std::numeric_limits<double>::infinity();
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
};

AngularFit FitAt(const std::vector<UnitRay>& rays, const Eigen::Vector3d& x_n) {
  AngularFit fit;
  double cost = 0.0;
  double min_depth = std::numeric_limits<double>::infinity();
  for (const UnitRay& ray : rays) {
    const Eigen::Vector3d d = x_n - ray.o_n;
    const double distance = d.norm();
    if (!(distance > 0.0)) return AngularFit();
    const Eigen::Vector3d d_hat = d / distance;
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - ray.u_n * ray.u_n.transpose();
    const Eigen::Vector3d e = P * d_hat;
    const Eigen::Matrix3d J = P * (Eigen::Matrix3d::Identity() - d_hat * d_hat.transpose()) / distance;
    cost += e.squaredNorm();
    min_depth = std::min(min_depth, ray.u_n.dot(d));
    fit.H += J.transpose() * J;
    fit.g += J.transpose() * e;
  }
  fit.cost = cost;
  fit.min_depth = min_depth;
  return fit;
}

// Gauss-Newton from x_n on E; a step is kept if it lowers E and leaves every
// depth positive. Returns the number of steps kept.
int RefineAngularError(const std::vector<UnitRay>& rays, int max_iterations, Eigen::Vector3d* x_n) {
  double mean_distance = 0.0;
  for (const UnitRay& ray : rays) mean_distance += (*x_n - ray.o_n).norm();
  mean_distance /= static_cast<double>(rays.size());
  AngularFit fit = FitAt(rays, *x_n);
  int kept = 0;
  while (kept < max_iterations && std::isfinite(fit.cost)) {
    const Eigen::Vector3d step = fit.H.ldlt().solve(-fit.g);
    if (!step.allFinite()) break;
    const Eigen::Vector3d x_next = *x_n + step;
    const AngularFit next = FitAt(rays, x_next);
    if (!(next.cost < fit.cost) || !(next.min_depth > 0.0)) break;
    *x_n = x_next;
    fit = next;
    ++kept;
    if (step.norm() <= kRelativeStepTolerance * mean_distance) break;
  }
  return kept;
}
}  // namespace

StatusOr<TriangulatedPoint> TriangulatePoint(const std::vector<TriangulationRay>& rays,
                                             const TriangulationOptions& options) {
  // 1. Check the input.
  if (const Status status = CheckOptions(options); !status.ok()) return status;
  StatusOr<std::vector<UnitRay>> unit_or = NormalizedRays(rays);
  if (!unit_or.ok()) return unit_or.status();
  const std::vector<UnitRay>& unit = unit_or.value();

  // 2. Degeneracy: parallax, then the lines (header).
  TriangulatedPoint result;
  result.parallax_rad = Parallax(unit);
  if (!(result.parallax_rad >= options.min_parallax_rad)) {
    return Status::Error("parallax: " + Degrees(result.parallax_rad) + " is below the minimum " +
                         Degrees(options.min_parallax_rad) + ": the rays are nearly parallel");
  }
  const LinearPoint linear = SolveLinearPoint(unit);
  const double min_lambda = OneMinusCos(options.min_parallax_rad);
  if (!(linear.lambda_min >= min_lambda)) {
    return Status::Error("parallax: the rays lie along nearly one line (lambda_min(sum P_i) = " +
                         Number(linear.lambda_min) + " < 1 - cos(min parallax) = " + Number(min_lambda) +
                         "): cameras facing each other across the point do not fix its depth");
  }
  result.condition = linear.lambda_min / static_cast<double>(unit.size());

  // 3. Gauss-Newton on the angular error from the linear point.
  result.m_n = linear.m_n;
  result.gauss_newton_iterations = RefineAngularError(unit, options.max_gauss_newton_iterations, &result.m_n);

  // 4. In front of every camera.
  result.min_depth_m = std::numeric_limits<double>::infinity();
  std::size_t shallowest = 0;
  for (std::size_t i = 0; i < unit.size(); ++i) {
    const Eigen::Vector3d d = result.m_n - unit[i].o_n;
    const double depth = unit[i].u_n.dot(d);
    if (depth < result.min_depth_m) {
      result.min_depth_m = depth;
      shallowest = i;
    }
    result.max_angle_error_rad = std::max(result.max_angle_error_rad, AngleBetween(unit[i].u_n, d));
  }
  if (!(result.min_depth_m > 0.0)) {
    return Status::Error("depth: the point is behind camera " + std::to_string(shallowest) + " (depth " +
                         Number(result.min_depth_m) + " m along its ray)");
  }
  return result;
}

}  // namespace obslam
