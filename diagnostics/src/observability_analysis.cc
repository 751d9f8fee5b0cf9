#include "obslam/diagnostics/observability_analysis.h"

#include <chrono>

#include <glog/logging.h>

#include "obslam/core/observation_schedule.h"
#include "obslam/core/pwcs_model.h"
#include "obslam/core/pwcs_segmentation.h"
#include "obslam/core/segments_trajectory.h"
#include "obslam/core/text_table.h"
#include "obslam/core/trajectory.h"
#include "obslam/diagnostics/dense_tom.h"
#include "obslam/diagnostics/landmark_eliminated_tom.h"
#include "obslam/diagnostics/observed_flight.h"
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
  a.null_space = DescribeNullSpace(dictionary, rank.null_space, rank.null_axes, NullSpaceColumns::Of(layout),
                                   options.angle_tolerance_rad);
  a.modes = NameObservableModes(layout, rank.null_space, rank.null_axes, rank.rank);
  a.rank = std::move(rank);
  return a;
}

// The method for a TOM of `rows` rows over `layout`: kAuto is dense up to
// kMaxDenseEntries entries.
TomMethod Resolve(TomMethod method, double rows, const StateLayout& layout) {
  if (method != TomMethod::kAuto) return method;
  return rows * layout.columns() <= kMaxDenseEntries ? TomMethod::kDense : TomMethod::kEliminated;
}

// Rank and null space of the TOM whose rows `generate` streams into a sink
// (V = 9 vehicle columns, or 15 with the bias errors), by `method` (resolved).
template <int V = kVehicleErrorDim, typename Generate>
SubspaceAnalysis AnalyzeTom(const Generate& generate, TomMethod method, const StateLayout& layout,
                            const std::vector<GaugeDirection>& dictionary, const ObservabilityOptions& options) {
  if (method == TomMethod::kDense) {
    BasicDenseTom<V> tom(layout.num_landmarks());
    generate(&tom);
    return Describe(ComputeNumericalRank(tom.Matrix(), options.rank), method, tom.rows(), layout,
                    dictionary, options);
  }
  BasicLandmarkEliminatedTom<V> tom(layout.num_landmarks());
  generate(&tom);
  return Describe(tom.Analyze(options.rank), method, tom.rows(), layout, dictionary, options);
}

std::string Observability(bool observable) { return observable ? "observable" : "unobservable"; }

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
  return g.name + ": PWCS says " + Observability(g.pwcs_observable) + ", the time-varying TOM says " +
         Observability(g.time_varying_observable) + ".";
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

namespace {

// The landmarks, and those no epoch sees.
void SetLandmarks(const std::vector<int>& ids, const std::vector<std::vector<int>>& seen_per_epoch,
                  ObservabilityReport* report) {
  report->landmark_ids = ids;
  report->states = 9 + 3 * static_cast<int>(ids.size());
  std::vector<bool> seen(ids.size(), false);
  for (const std::vector<int>& e : seen_per_epoch) {
    for (int l : e) {
      CHECK(l >= 0 && l < static_cast<int>(ids.size())) << "landmark index " << l;  // the layout's, by construction
      seen[static_cast<std::size_t>(l)] = true;
    }
  }
  for (std::size_t l = 0; l < ids.size(); ++l) {
    if (!seen[l]) report->never_seen_ids.push_back(ids[l]);
  }
}

// The PWCS analysis of a model: a LOM per segment, then the TOM. The LOMs
// take the TOM's method: for a large flight, a hundred dense SVDs of LOMs
// with tens of landmarks would cost more than the rest of the analysis.
void AnalyzePwcs(const PwcsModel& pwcs, const std::vector<double>& segment_start_s, const StateLayout& layout,
                 const std::vector<GaugeDirection>& dictionary, const ObservabilityOptions& options,
                 ObservabilityReport* report) {
  report->has_pwcs = true;
  PwcsOptions pwcs_options;
  pwcs_options.transition = options.transition;
  pwcs_options.sign = options.sign;
  double pwcs_rows = 0.0;
  for (const PwcsSegment& seg : pwcs.segments) {
    pwcs_rows += 3.0 * (pwcs_options.max_power + 1) * static_cast<double>(seg.seen.size());
  }
  const TomMethod method = Resolve(options.method, pwcs_rows, layout);
  for (std::size_t j = 0; j < pwcs.segments.size(); ++j) {
    const PwcsSegment& seg = pwcs.segments[j];
    SegmentLom lom;
    lom.index = static_cast<int>(j) + 1;
    lom.start_s = segment_start_s[j];
    lom.duration_s = seg.duration_s;
    lom.f_n = seg.f_n;
    StateLayout local;
    for (int c : seg.seen) local.landmark_ids.push_back(layout.landmark_ids[static_cast<std::size_t>(c)]);
    lom.seen_ids = local.landmark_ids;
    NavState at_start;
    at_start.p_n = seg.p_start_n;
    at_start.v_n = seg.v_start_n;
    lom.lom = AnalyzeTom([&](TomRows* sink) { AppendPwcsLomRows(pwcs, static_cast<int>(j), pwcs_options, sink); },
                         method, local, GaugeDictionary(local, at_start), options);
    report->segments.push_back(std::move(lom));
  }
  report->pwcs = AnalyzeTom([&](TomRows* sink) { AppendPwcsTomRows(pwcs, pwcs_options, sink); }, method, layout,
                            dictionary, options);
  report->null_space_angle_rad = MaxNullSpaceAngle(report->pwcs.rank, report->time_varying.rank);
}

// Gauge table: the global directions, and those free in either analysis.
void FillGauges(const std::vector<GaugeDirection>& dictionary, const StateLayout& layout,
                const ObservabilityOptions& options, ObservabilityReport* report) {
  const NullSpaceColumns columns = NullSpaceColumns::Of(layout);
  Eigen::MatrixXd named(layout.columns(), 0);  // the vehicle entries' time-varying null directions so far
  for (const GaugeDirection& g : dictionary) {
    const RankResult& tv = report->time_varying.rank;
    const GaugeMembership t = Membership(g, tv.null_space, tv.null_axes, columns, options.angle_tolerance_rad);
    // A direction an earlier entry names (the velocity along v_0 that scale is).
    if (!g.is_landmark() && t.free_dimensions > 0) {
      if (WithinSpan(t.directions, named, options.angle_tolerance_rad)) continue;
      Eigen::MatrixXd grown(named.rows(), named.cols() + t.directions.cols());
      grown << named, t.directions;
      named = grown;
    }
    GaugeRow row;
    row.name = g.name;
    row.time_varying_observable = !t.unobservable(g);
    row.time_varying_angle_rad = t.max_angle_rad;
    if (report->has_pwcs) {
      const RankResult& pwcs = report->pwcs.rank;
      const GaugeMembership p = Membership(g, pwcs.null_space, pwcs.null_axes, columns, options.angle_tolerance_rad);
      row.pwcs_observable = !p.unobservable(g);
      row.pwcs_angle_rad = p.max_angle_rad;
    } else {
      row.pwcs_observable = row.time_varying_observable;
    }
    if (!g.always_reported && row.pwcs_observable && row.time_varying_observable) continue;
    if (row.pwcs_observable != row.time_varying_observable) report->disagreements.push_back(Disagreement(row));
    report->gauges.push_back(row);
  }
  // Subspaces are called equal only under kSubspacesAgreeRad.
  const bool same = report->pwcs.rank.nullity() == report->time_varying.rank.nullity() &&
                    report->null_space_angle_rad < kSubspacesAgreeRad;
  if (report->has_pwcs && !same && report->disagreements.empty()) {
    report->disagreements.push_back("the null spaces differ (nullity " + std::to_string(report->pwcs.rank.nullity()) +
                                    " vs " + std::to_string(report->time_varying.rank.nullity()) +
                                    ", largest principal angle " + FormatG(report->null_space_angle_rad, 2) +
                                    " rad, agreement needs under " + FormatG(kSubspacesAgreeRad, 1) +
                                    ") in directions the dictionary does not name");
  }
}

// The analysis with bias errors: `generate` streams the biased rows.
template <typename Generate>
void AnalyzeBiases(const Generate& generate, const StateLayout& layout, const NavState& x0, const Eigen::Vector3d& g_n,
                   const ObservabilityOptions& options, ObservabilityReport* report) {
  StateLayout biased = layout;
  biased.biases = true;
  std::vector<GaugeDirection> dictionary = GaugeDictionary(biased, x0);
  for (GaugeDirection& g : BiasDirections(x0, g_n)) dictionary.push_back(std::move(g));
  report->has_biases = true;
  const TomMethod method = Resolve(options.method, 3.0 * static_cast<double>(report->observations), biased);
  report->biased = AnalyzeTom<kBiasedVehicleErrorDim>(generate, method, biased, dictionary, options);
  const NullSpaceColumns columns = NullSpaceColumns::Of(biased);
  for (const GaugeDirection& g : dictionary) {
    const RankResult& b = report->biased.rank;
    const GaugeMembership m = Membership(g, b.null_space, b.null_axes, columns, options.angle_tolerance_rad);
    // (Landmarks never seen are in the null space line; biases change nothing for them.)
    if (g.is_landmark() || (!g.always_reported && !m.unobservable(g))) continue;
    report->bias_directions.push_back({g.name, !m.unobservable(g), m.max_angle_rad});
  }
}

// The segment start times [s, from t0] of a model.
std::vector<double> SegmentStarts(const PwcsModel& model) {
  std::vector<double> starts;
  double t = 0.0;
  for (const PwcsSegment& s : model.segments) {
    starts.push_back(t);
    t += s.duration_s;
  }
  return starts;
}

// States at t0 and at every epoch, and the landmarks each sees.
struct StatesAtEpochs {
  std::vector<TimeNs> times;
  std::vector<NavState> states;
  std::vector<std::vector<int>> seen_at;
};

StatesAtEpochs Stack(const StateEpoch& first, const std::vector<StateEpoch>& epochs) {
  StatesAtEpochs s;
  s.times.push_back(first.t_ns);
  s.states.push_back(first.state);
  s.seen_at.push_back(first.landmarks);
  for (const StateEpoch& e : epochs) {
    if (e.t_ns <= s.times.back()) {
      s.seen_at.back().insert(s.seen_at.back().end(), e.landmarks.begin(), e.landmarks.end());
      continue;
    }
    s.times.push_back(e.t_ns);
    s.states.push_back(e.state);
    s.seen_at.push_back(e.landmarks);
  }
  return s;
}

}  // namespace

Status CheckBiasOptions(const ObservabilityOptions& options) {
  if (options.biases && options.sign == AttitudeSign::kPaper) {
    return Status::Error("the analysis with IMU biases has the consistent attitude sign only (--sign consistent)");
  }
  return Status::Ok();
}

StatusOr<ObservabilityReport> AnalyzeObservability(const Scenario& scenario,
                                                   const ObservabilityOptions& options) {
  const auto start_time = std::chrono::steady_clock::now();
  if (Status s = CheckBiasOptions(options); !s.ok()) return s;
  if (scenario.camera.model == CameraModel::kPinhole) {
    // Bearings: the time-varying analysis along the flight, every landmark in view.
    StatusOr<ObservedFlight> flight = ObservedFlightOfScenario(scenario);
    if (!flight.ok()) return flight.status();
    return AnalyzeObservability(flight.value(), options);
  }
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
  std::vector<std::vector<int>> seen_per_epoch;
  for (const CameraEpoch& e : schedule.epochs) seen_per_epoch.push_back(e.landmarks);
  SetLandmarks(layout.landmark_ids, seen_per_epoch, &report);

  const NavState x0 = trajectory.Sample(trajectory.start_ns()).state;
  const std::vector<GaugeDirection> dictionary = GaugeDictionary(layout, x0);
  report.time_varying = AnalyzeTom(
      [&](TomRows* sink) {
        AppendTimeVaryingTomRows(trajectory, landmarks_n, schedule, options.sign, sink);
      },
      Resolve(options.method, 3.0 * static_cast<double>(schedule.num_observations), layout), layout, dictionary,
      options);
  if (options.biases) {
    AnalyzeBiases(
        [&](BiasedTomRows* sink) {
          AppendBiasedTimeVaryingTomRows(trajectory, landmarks_n, schedule, scenario.imu.rate_hz, sink);
        },
        layout, x0, trajectory.gravity_n(), options, &report);
  }

  // PWCS: the flight's own segments, or those found in its specific force.
  if (const auto* segments = dynamic_cast<const SegmentsTrajectory*>(&trajectory)) {
    const PwcsModel pwcs = MakePwcsModel(*segments, landmarks_n, schedule);
    std::vector<double> starts;
    for (std::size_t j = 0; j < pwcs.segments.size(); ++j) {
      starts.push_back(ToSeconds(segments->segment_start_ns(static_cast<int>(j))));
    }
    report.segments_source = "the scenario's segments";
    AnalyzePwcs(pwcs, starts, layout, dictionary, options, &report);
  } else {
    StateEpoch first{trajectory.start_ns(), x0, {}, {}};
    std::vector<StateEpoch> epochs;
    for (const CameraEpoch& e : schedule.epochs) epochs.push_back({e.t_ns, trajectory.Sample(e.t_ns).state, e.landmarks, {}});
    std::vector<SpecificForceSample> f;
    const TimeNs step = FromSeconds(1.0 / scenario.imu.rate_hz);
    for (TimeNs t = trajectory.start_ns(); t <= trajectory.end_ns(); t += step) f.push_back({t, trajectory.Sample(t).f_n});
    SegmentationOptions segmentation;
    segmentation.sigma = scenario.imu.accel_noise;
    std::vector<TimeNs> boundaries;
    const std::vector<FoundSegment> found = FindSpecificForceSegments(f, segmentation);
    for (std::size_t i = 1; i < found.size(); ++i) boundaries.push_back(found[i].start_ns);
    const StatesAtEpochs s = Stack(first, epochs);
    if (s.times.size() >= 2) {
      const PwcsModel pwcs = MakePwcsModelFromStates(s.times, s.states, s.seen_at, landmarks_n,
                                                     trajectory.gravity_n(), boundaries);
      report.segments_source = "found in the specific force of the trajectory";
      AnalyzePwcs(pwcs, SegmentStarts(pwcs), layout, dictionary, options, &report);
    }
  }
  FillGauges(dictionary, layout, options, &report);
  report.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return report;
}

StatusOr<ObservabilityReport> AnalyzeObservability(const ObservedFlight& flight, const ObservabilityOptions& options) {
  const auto start_time = std::chrono::steady_clock::now();
  if (flight.epochs.empty()) return Status::Error(flight.name + ": no camera epoch to analyse");
  if (Status s = CheckBiasOptions(options); !s.ok()) return s;
  ObservabilityReport report;
  report.scenario = flight.name;
  report.camera = flight.camera;
  report.source = flight.source;
  report.options = options;
  report.epochs = static_cast<int>(flight.epochs.size());
  std::vector<std::vector<int>> seen_per_epoch;
  for (const StateEpoch& e : flight.epochs) {
    report.observations += e.landmarks.size();
    seen_per_epoch.push_back(e.landmarks);
  }
  StateLayout layout;
  layout.landmark_ids = flight.landmark_ids;
  SetLandmarks(layout.landmark_ids, seen_per_epoch, &report);
  const bool bearings = flight.bearing_only();
  const std::vector<GaugeDirection> dictionary = GaugeDictionary(layout, flight.first.state, bearings);
  report.time_varying = AnalyzeTom(
      [&](TomRows* sink) {
        AppendTimeVaryingTomRows(flight.first, flight.epochs, flight.landmarks_n, flight.g_n, options.sign, sink);
      },
      Resolve(options.method, (bearings ? 2.0 : 3.0) * static_cast<double>(report.observations), layout), layout,
      dictionary, options);
  if (options.biases) {
    AnalyzeBiases(
        [&](BiasedTomRows* sink) {
          AppendBiasedTimeVaryingTomRows(flight.first, flight.epochs, flight.landmarks_n, flight.g_n, sink);
        },
        layout, flight.first.state, flight.g_n, options, &report);
  }
  const StatesAtEpochs s = Stack(flight.first, flight.epochs);
  if (bearings) {
    report.no_pwcs = "the paper's PWCS model has relative-position measurements only, not bearings";
  } else if (s.times.size() < 2) {
    report.no_pwcs = "the flight has a single epoch";
  } else {
    const PwcsModel pwcs =
        MakePwcsModelFromStates(s.times, s.states, s.seen_at, flight.landmarks_n, flight.g_n, flight.segment_boundaries);
    report.segments_source = flight.segments_source;
    AnalyzePwcs(pwcs, SegmentStarts(pwcs), layout, dictionary, options, &report);
  }
  FillGauges(dictionary, layout, options, &report);
  report.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return report;
}

}  // namespace obslam
