// The gauges of a Ceres problem of one's own: five poses (Eigen quaternion
// R_wb and position p_wb) observe eight landmarks by their position in the
// body frame. Without a prior the problem leaves the six rigid motions of the
// world free; a prior on the first pose fixes them. Exits non-zero when the
// analysis says otherwise.
#include <cstdio>
#include <random>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <Eigen/Geometry>

#include "obslam/diagnostics/problem_gauges.h"

namespace {

// r = R_wb^T (m - p_wb) - z_b.
struct RelativePosition {
  Eigen::Vector3d z_b;
  template <typename T>
  bool operator()(const T* q_xyzw, const T* p_wb, const T* m, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> R_wb(q_xyzw);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_wb), l(m);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> residual(r);
    residual = R_wb.conjugate() * (l - p) - z_b.cast<T>();
    return true;
  }
};

// r = (p_wb - p0, 2 vec(q0^-1 R_wb)) / sigma: a prior on a whole pose.
struct PosePrior {
  Eigen::Quaterniond q0;
  Eigen::Vector3d p0;
  double sigma;
  template <typename T>
  bool operator()(const T* q_xyzw, const T* p_wb, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> R_wb(q_xyzw);
    const Eigen::Quaternion<T> d = q0.cast<T>().conjugate() * R_wb;
    for (int i = 0; i < 3; ++i) {
      r[i] = (p_wb[i] - T(p0[i])) / T(sigma);
      r[3 + i] = T(2.0) * d.vec()[i] / T(sigma);
    }
    return true;
  }
};

int CountFree(const obslam::ProblemGaugeReport& report) {
  int free = 0;
  for (const obslam::ProblemGaugeEntry& e : report.gauges) free += e.status == obslam::GaugeStatus::kFree;
  return free;
}

}  // namespace

int main() {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Eigen::Quaterniond> q(5);
  std::vector<Eigen::Vector3d> p(5), m(8);
  for (int k = 0; k < 5; ++k) {
    q[k] = Eigen::AngleAxisd(n(rng), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.1 * n(rng), Eigen::Vector3d::UnitX());
    p[k] = Eigen::Vector3d(4.0 * k, n(rng), 10.0 + n(rng));
  }
  for (Eigen::Vector3d& l : m) l = Eigen::Vector3d(20.0 * n(rng), 20.0 * n(rng), n(rng));

  ceres::Problem problem;
  obslam::ProblemGaugeSpec spec;
  std::vector<ceres::ResidualBlockId> observations;
  for (int k = 0; k < 5; ++k) {
    problem.AddParameterBlock(q[k].coeffs().data(), 4, new ceres::EigenQuaternionManifold);
    spec.AddAttitude(q[k].coeffs().data(), obslam::RotationStorage::kQuaternionXyzw,
                     obslam::RotationDirection::kBodyToWorld, "q" + std::to_string(k));
    spec.AddPoint(p[k].data(), "p" + std::to_string(k));
    for (Eigen::Vector3d& l : m) {
      observations.push_back(problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<RelativePosition, 3, 4, 3, 3>(
              new RelativePosition{q[k].conjugate() * (l - p[k])}),
          nullptr, q[k].coeffs().data(), p[k].data(), l.data()));
    }
  }
  for (std::size_t i = 0; i < m.size(); ++i) spec.AddPoint(m[i].data(), "m" + std::to_string(i));
  spec.AddResidualGroup("relative positions", observations);

  const auto analyze = [&](const char* title) {
    const obslam::StatusOr<obslam::ProblemGaugeReport> report = obslam::AnalyzeProblemGauges(&problem, spec);
    if (!report.ok()) {
      std::fprintf(stderr, "gauge analysis failed: %s\n", report.status().message().c_str());
      return -1;
    }
    std::printf("%s\n%s\n", title, report.value().Text().c_str());
    return CountFree(report.value());
  };
  const int free_without = analyze("relative positions only:");
  const ceres::ResidualBlockId prior = problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<PosePrior, 6, 4, 3>(new PosePrior{q[0], p[0], 0.1}), nullptr,
      q[0].coeffs().data(), p[0].data());
  spec.AddResidualGroup("prior on the first pose", {prior});
  const int free_with = analyze("with a prior on the first pose:");
  return free_without == 6 && free_with == 0 ? 0 : 1;
}
