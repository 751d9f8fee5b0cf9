#ifndef OBSLAM_TESTS_DIAGNOSTICS_SCENARIO_FIXTURES_H_
#define OBSLAM_TESTS_DIAGNOSTICS_SCENARIO_FIXTURES_H_

// Scenarios and their TOMs for the observability tests: the paper's cases,
// scaled copies (m -> km) and random generic flights.

#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/observation_schedule.h"
#include "obslam/core/segments_trajectory.h"
#include "obslam/diagnostics/dense_tom.h"
#include "obslam/diagnostics/landmark_eliminated_tom.h"
#include "obslam/diagnostics/pwcs_observability.h"
#include "obslam/diagnostics/time_varying_observability.h"

namespace obslam::testing {

// Everything the TOM generators need, built once from a scenario.
struct TomInputs {
  Scenario scenario;
  SegmentsTrajectory trajectory;
  ObservationSchedule schedule;
  std::vector<Eigen::Vector3d> landmarks_n;
  PwcsModel pwcs;

  explicit TomInputs(Scenario s)
      : scenario(std::move(s)),
        trajectory(scenario.initial, scenario.trajectory.segments, scenario.gravity_n()),
        schedule(BuildObservationSchedule(scenario, trajectory).value()) {
    for (const LandmarkSpec& lm : scenario.landmarks) landmarks_n.push_back(lm.m_n);
    pwcs = MakePwcsModel(trajectory, landmarks_n, schedule);
  }
  int num_landmarks() const { return static_cast<int>(landmarks_n.size()); }

  Eigen::MatrixXd DensePwcs(const PwcsOptions& options = {}) const {
    DenseTom tom(num_landmarks());
    AppendPwcsTomRows(pwcs, options, &tom);
    return tom.Matrix();
  }
  Eigen::MatrixXd DenseTimeVarying(AttitudeSign sign = AttitudeSign::kConsistent) const {
    DenseTom tom(num_landmarks());
    AppendTimeVaryingTomRows(trajectory, landmarks_n, schedule, sign, &tom);
    return tom.Matrix();
  }
  RankResult EliminatedPwcs(const PwcsOptions& options = {}, const RankOptions& rank = {}) const {
    LandmarkEliminatedTom tom(num_landmarks());
    AppendPwcsTomRows(pwcs, options, &tom);
    return tom.Analyze(rank);
  }
  RankResult EliminatedTimeVarying(AttitudeSign sign = AttitudeSign::kConsistent,
                                   const RankOptions& rank = {}) const {
    LandmarkEliminatedTom tom(num_landmarks());
    AppendTimeVaryingTomRows(trajectory, landmarks_n, schedule, sign, &tom);
    return tom.Analyze(rank);
  }
};

inline Scenario PaperCase(int c) {
  return LoadScenario("paper-case-" + std::to_string(c)).value();
}

// The same flight with every length in kilometres (gravity in km/s^2).
inline Scenario InKilometres(Scenario s) {
  s.gravity *= 1e-3;
  s.initial.p_n *= 1e-3;
  s.initial.v_n *= 1e-3;
  for (auto& seg : s.trajectory.segments) seg.f_n *= 1e-3;
  for (auto& lm : s.landmarks) lm.m_n *= 1e-3;
  return s;
}

// ||Q_s n_s|| / ||n_s|| in the column-scaled coordinates of numerical_rank.h
// (Q_s = Q D, n_s = D^{-1} n): how far n is from being annihilated, on the
// scale the rank decision uses.
inline double ScaledResidual(const Eigen::MatrixXd& Q, const Eigen::VectorXd& n) {
  const Eigen::VectorXd d = UnitColumnScales(Q);
  const Eigen::VectorXd n_s = d.cwiseInverse().asDiagonal() * n;
  return (Q * d.asDiagonal() * n_s).norm() / n_s.norm();
}

// The yaw null vector of DESIGN.md at (p0, v0, landmarks):
// [u x p0; u x v0; -u; u x m_1; ...], u = up.
inline Eigen::VectorXd YawNullVector(const Scenario& s) {
  const Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
  Eigen::VectorXd n(9 + 3 * static_cast<int>(s.landmarks.size()));
  n.head<3>() = u.cross(s.initial.p_n);
  n.segment<3>(3) = u.cross(s.initial.v_n);
  n.segment<3>(6) = -u;
  for (std::size_t l = 0; l < s.landmarks.size(); ++l) {
    n.segment<3>(9 + 3 * static_cast<int>(l)) = u.cross(s.landmarks[l].m_n);
  }
  return n;
}

// A generic flight: 2-4 segments of random specific force and duration, a
// random initial attitude and velocity, random landmarks. Every segment sees
// at least one landmark at every epoch (explicit visibility); the last
// `never_seen` landmarks are in no segment.
inline Scenario RandomScenario(std::mt19937& rng, int never_seen) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Scenario s;
  s.name = "random";
  s.source = "random";
  s.initial.p_n = {50 * u(rng), 50 * u(rng), 100 + 20 * u(rng)};
  s.initial.v_n = {5 * u(rng), 5 * u(rng), u(rng)};
  const int segments = 2 + static_cast<int>(rng() % 3);
  for (int j = 0; j < segments; ++j) {
    SpecificForceSegment seg;
    seg.duration_s = 2.0 + 3.0 * (u(rng) + 1.0);
    seg.f_n = {u(rng), u(rng), 9.81 + u(rng)};
    s.trajectory.segments.push_back(seg);
  }
  const int seen = 1 + static_cast<int>(rng() % 4);
  for (int l = 0; l < seen + never_seen; ++l) {
    s.landmarks.push_back({l + 1, {80 * u(rng), 80 * u(rng), 5 * u(rng)}, false});
  }
  std::vector<std::vector<int>> visibility;
  for (int j = 0; j < segments; ++j) {
    std::vector<int> ids;
    for (int l = 0; l < seen; ++l) {
      if (l == j % seen || l % segments == j || rng() % 2 == 0) ids.push_back(l + 1);
    }
    visibility.push_back(ids);
  }
  s.visibility = visibility;
  s.camera.rate_hz = 2.0;
  return s;
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_DIAGNOSTICS_SCENARIO_FIXTURES_H_
