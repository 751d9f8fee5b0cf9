#include "obslam/diagnostics/observability_analysis.h"

#include <chrono>
#include <set>

#include "obslam/core/observation_schedule.h"
#include "obslam/core/segments_trajectory.h"
#include "obslam/core/trajectory.h"
#include "obslam/diagnostics/dense_tom.h"
#include "obslam/diagnostics/landmark_eliminated_tom.h"
#include "obslam/diagnostics/pwcs_observability.h"
#include "obslam/diagnostics/state_layout.h"
#include "obslam/diagnostics/subspace.h"
#include "obslam/diagnostics/time_varying_observability.h"

namespace obslam {

namespace {

constexpr double kMaxDenseEntries = 4e6;

SubspaceAnalysis Describe(RankResult rank, TomMethod method, int rows, const StateLayout& layout,
                          const std::vector<GaugeDirection>& dictionary,
                          const ObservabilityOptions& options) {
  SubspaceAnalysis a;
  a.method = method;
  a.rows = rows;
  a.null_space = DescribeNullSpace(dictionary, rank.null_space, NullSpaceColumns::Of(layout), options.angle_tolerance_rad);
  a.modes = NameObservableModes(layout, rank.null_space, rank.rank);
  a.rank = std::move(rank);
  return a;
}

// Rank and null space of the TOM whose rows `generate` streams into a sink.
template <typename Generate>
SubspaceAnalysis AnalyzeTom(const Generate& generate, double rows, const StateLayout& layout,
                            const std::vector<GaugeDirection>& dictionary,
                            const ObservabilityOptions& options) {
  TomMethod method = options.method;
  if (method == TomMethod::kAuto) {
    method = rows * layout.columns() <= kMaxDenseEntries ? TomMethod::kDense : TomMethod::kEliminated;
  }
  if (method == TomMethod::kDense) {
    DenseTom tom(layout.num_landmarks());
    generate(&tom);
    return Describe(ComputeNumericalRank(tom.Matrix(), options.rank), method, tom.rows(), layout,
                    dictionary, options);
  }
  LandmarkEliminatedTom tom(layout.num_landmarks());
  generate(&tom);
  return Describe(tom.Analyze(options.rank), method, tom.rows(), layout, dictionary, options);
}

std::string Status(bool observable) { return observable ? "observable" : "unobservable"; }

std::string Disagreement(const GaugeRow& g) {
  if (g.name == "yaw" && g.pwcs_observable && !g.time_varying_observable) {
    return "yaw: the time-varying TOM, linearised along the true trajectory, has rotation about "
           "gravity in its null space; the PWCS TOM reports it observable. PWCS freezes "
           "r = m - p at each segment start while the vehicle moves, so its rows H F Phi and "
           "H F^2 Phi carry yaw information the real system does not have: rotating the whole "
           "world about the gravity axis changes no IMU reading and no relative observation. "
           "Trust the time-varying result; only absolute information (a position fix, a known "
           "landmark, a heading sensor) fixes yaw.";
  }
  return g.name + ": PWCS says " + Status(g.pwcs_observable) + ", the time-varying TOM says " +
         Status(g.time_varying_observable) + ".";
}

}  // namespace

std::string ToString(TomMethod method) {
  switch (method) {
    case TomMethod::kAuto:
      return "auto";
    case TomMethod::kDense:
      return "dense";
    case TomMethod::kEliminated:
      return "eliminated";
  }
  return "?";
}

bool FromString(std::string_view text, TomMethod* method) {
  for (TomMethod m : {TomMethod::kAuto, TomMethod::kDense, TomMethod::kEliminated}) {
    if (text == ToString(m)) {
      *method = m;
      return true;
    }
  }
  return false;
}

StatusOr<ObservabilityReport> AnalyzeObservability(const Scenario& scenario,
                                                   const ObservabilityOptions& options) {
  const auto start_time = std::chrono::steady_clock::now();
  StatusOr<std::unique_ptr<Trajectory>> trajectory_or = MakeTrajectory(scenario);
  if (!trajectory_or.ok()) return trajectory_or.status();
  const Trajectory& trajectory = *trajectory_or.value();
  StatusOr<ObservationSchedule> schedule_or = BuildObservationSchedule(scenario, trajectory);
  if (!schedule_or.ok()) return schedule_or.status();
  const ObservationSchedule& schedule = schedule_or.value();

  ObservabilityReport report;
  report.scenario = scenario.name;
  report.camera = ToString(scenario.camera.model);
  report.options = options;
  report.epochs = static_cast<int>(schedule.epochs.size());
  report.observations = schedule.num_observations;

  std::vector<Eigen::Vector3d> landmarks_n;
  StateLayout layout;
  for (const LandmarkSpec& lm : scenario.landmarks) {
    landmarks_n.push_back(lm.m_n);
    layout.landmark_ids.push_back(lm.id);
  }
  report.landmark_ids = layout.landmark_ids;
  report.states = layout.columns();
  std::set<int> seen;
  for (const CameraEpoch& e : schedule.epochs) seen.insert(e.landmarks.begin(), e.landmarks.end());
  for (int l = 0; l < layout.num_landmarks(); ++l) {
    if (seen.count(l) == 0) report.never_seen_ids.push_back(layout.landmark_ids[static_cast<std::size_t>(l)]);
  }

  const NavState x0 = trajectory.Sample(trajectory.start_ns()).state;
  const std::vector<GaugeDirection> dictionary = GaugeDictionary(layout, x0);
  report.time_varying = AnalyzeTom(
      [&](TomRows* sink) {
        AppendTimeVaryingTomRows(trajectory, landmarks_n, schedule, options.sign, sink);
      },
      3.0 * static_cast<double>(schedule.num_observations), layout, dictionary, options);

  // PWCS: one LOM per segment, then the TOM (piecewise-constant flights only).
  const auto* segments = dynamic_cast<const SegmentsTrajectory*>(&trajectory);
  report.has_pwcs = segments != nullptr;
  if (report.has_pwcs) {
    const PwcsModel pwcs = MakePwcsModel(*segments, landmarks_n, schedule);
    PwcsOptions pwcs_options;
    pwcs_options.transition = options.transition;
    pwcs_options.sign = options.sign;
    double pwcs_rows = 0.0;
    for (std::size_t j = 0; j < pwcs.segments.size(); ++j) {
      const PwcsSegment& seg = pwcs.segments[j];
      pwcs_rows += 9.0 * static_cast<double>(seg.seen.size());
      SegmentLom lom;
      lom.index = static_cast<int>(j) + 1;
      lom.start_s = ToSeconds(segments->segment_start_ns(static_cast<int>(j)));
      lom.duration_s = seg.duration_s;
      lom.f_n = seg.f_n;
      StateLayout local;
      for (int c : seg.seen) {
        local.landmark_ids.push_back(layout.landmark_ids[static_cast<std::size_t>(c)]);
      }
      lom.seen_ids = local.landmark_ids;
      NavState at_start;
      at_start.p_n = seg.p_start_n;
      at_start.v_n = seg.v_start_n;
      const Eigen::MatrixXd Q = PwcsLocalObservabilityMatrix(pwcs, static_cast<int>(j), pwcs_options);
      lom.lom = Describe(ComputeNumericalRank(Q, options.rank), TomMethod::kDense,
                         static_cast<int>(Q.rows()), local,
                         GaugeDictionary(local, at_start), options);
      report.segments.push_back(std::move(lom));
    }
    report.pwcs = AnalyzeTom([&](TomRows* sink) { AppendPwcsTomRows(pwcs, pwcs_options, sink); },
                             pwcs_rows, layout, dictionary, options);
    report.null_space_angle_rad =
        MaxPrincipalAngle(report.pwcs.rank.null_space, report.time_varying.rank.null_space);
  }

  // Gauge table: the global directions, and landmarks that are free in either analysis.
  for (const GaugeDirection& g : dictionary) {
    const GaugeMembership t =
        Membership(g, report.time_varying.rank.null_space, NullSpaceColumns::Of(layout), options.angle_tolerance_rad);
    GaugeRow row;
    row.name = g.name;
    row.time_varying_observable = !t.unobservable(g);
    row.time_varying_angle_rad = t.max_angle_rad;
    if (report.has_pwcs) {
      const GaugeMembership p = Membership(g, report.pwcs.rank.null_space, NullSpaceColumns::Of(layout),
                                            options.angle_tolerance_rad);
      row.pwcs_observable = !p.unobservable(g);
      row.pwcs_angle_rad = p.max_angle_rad;
    } else {
      row.pwcs_observable = row.time_varying_observable;
    }
    if (!g.always_reported && row.pwcs_observable && row.time_varying_observable) continue;
    if (row.pwcs_observable != row.time_varying_observable) {
      report.disagreements.push_back(Disagreement(row));
    }
    report.gauges.push_back(row);
  }
  report.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return report;
}

}  // namespace obslam
