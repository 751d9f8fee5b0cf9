#ifndef OBSLAM_DIAGNOSTICS_OBSERVABILITY_ANALYSIS_H_
#define OBSLAM_DIAGNOSTICS_OBSERVABILITY_ANALYSIS_H_

// The observability analysis of a scenario: the paper's PWCS analysis (LOM per
// segment, TOM) next to the time-varying TOM along the true trajectory, with
// their null spaces named in gauge directions, their observable modes, a gauge
// table and the directions in which the two disagree.
//
// Expected answer (DESIGN.md): the time-varying TOM is rank-deficient by
// exactly four (translation x/y/z and yaw) plus three per landmark never
// seen; the PWCS TOM, with r frozen per segment, loses yaw from its null
// space as soon as the specific force changes direction.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "obslam/core/ins_error_model.h"
#include "obslam/core/scenario.h"
#include "obslam/core/status.h"
#include "obslam/diagnostics/gauge_directions.h"
#include "obslam/diagnostics/numerical_rank.h"
#include "obslam/diagnostics/observable_modes.h"
#include "obslam/diagnostics/time_varying_observability.h"

namespace obslam {

// Two null spaces agree when their dimensions are equal and their largest
// principal angle is under this [rad].
inline constexpr double kSubspacesAgreeRad = 1e-6;

// How a TOM's rank and null space are computed.
enum class TomMethod {
  kAuto,        // dense when the stacked matrix is small (<= 4e6 entries).
  kDense,       // column-scaled SVD of the stacked matrix.
  kEliminated,  // landmarks eliminated as rows stream in (landmark_eliminated_tom.h).
};
std::string ToString(TomMethod method);
bool FromString(std::string_view text, TomMethod* method);

struct ObservabilityOptions {
  TransitionOrder transition = TransitionOrder::kExact;  // PWCS transition.
  AttitudeSign sign = AttitudeSign::kConsistent;
  TomMethod method = TomMethod::kAuto;
  RankOptions rank;
  double angle_tolerance_rad = kGaugeAngleTolerance;  // gauge membership of N.
  // Also analyse the time-varying TOM with constant IMU bias errors
  // (time_varying_observability.h's biased rows; consistent sign only).
  bool biases = false;
};

// One matrix analysed: rank, null space in gauge terms, observable modes.
struct SubspaceAnalysis {
  TomMethod method = TomMethod::kDense;  // kDense or kEliminated, never kAuto.
  int rows = 0;
  RankResult rank;
  NullSpaceDescription null_space;
  ObservableModes modes;
};

struct SegmentLom {
  int index = 0;  // 1-based, as in the paper.
  double start_s = 0.0;
  double duration_s = 0.0;
  Eigen::Vector3d f_n = Eigen::Vector3d::Zero();
  std::vector<int> seen_ids;
  SubspaceAnalysis lom;
};

struct GaugeRow {
  std::string name;
  bool pwcs_observable = true;
  bool time_varying_observable = true;
  double pwcs_angle_rad = 0.0;          // largest angle of the direction to the null space.
  double time_varying_angle_rad = 0.0;
};

// A named direction of the analysis with bias errors (gauge_directions.h's
// dictionary and BiasDirections): in its null space or not.
struct BiasDirectionRow {
  std::string name;
  bool observable = true;
  double angle_rad = 0.0;  // largest angle of the direction to the null space.
};

struct ObservabilityReport {
  std::string scenario;
  std::string camera;
  std::string source;  // of a recorded flight's states: "the ground truth", "the smoother's estimate"
  std::vector<int> landmark_ids;
  std::vector<int> never_seen_ids;
  int states = 0;
  int epochs = 0;
  std::size_t observations = 0;
  ObservabilityOptions options;

  // The PWCS analysis: the scenario's segments, or those found in the
  // specific force (pwcs_segmentation.h) of a pose-file flight or a recorded
  // one; absent only for a flight of a single epoch.
  bool has_pwcs = false;
  std::string no_pwcs;  // why not, when not
  std::string segments_source;
  std::vector<SegmentLom> segments;
  SubspaceAnalysis pwcs;
  SubspaceAnalysis time_varying;
  std::vector<GaugeRow> gauges;
  // With options.biases: the time-varying TOM over (dp, dv, psi, db_a, db_g,
  // dm...) and its directions (the tilt/bias pairs and translations, yaw,
  // roll, pitch always; velocity and bias axes when free). At constant
  // attitude the null space gains roll_accel_bias and pitch_accel_bias; an
  // attitude change makes them observable.
  bool has_biases = false;
  SubspaceAnalysis biased;
  std::vector<BiasDirectionRow> bias_directions;
  // Largest principal angle between the two null spaces (the smaller one
  // measured inside the larger one).
  double null_space_angle_rad = 0.0;
  std::vector<std::string> disagreements;
  double elapsed_s = 0.0;
};

// A pinhole scenario is analysed as its flight (observed_flight.h's
// ObservedFlightOfScenario: bearing rows, no PWCS).
StatusOr<ObservabilityReport> AnalyzeObservability(const Scenario& scenario,
                                                   const ObservabilityOptions& options);

// A flight given as states (a recorded flight: its ground truth or an
// estimate), as the analyses see it: the first state, the camera epochs with
// their states and the landmarks each sees (indices into landmarks_n), and
// the change points of its PWCS segments. The time-varying TOM comes from
// the states (Phi between them, time_varying_observability.h), the PWCS model
// from the states between the change points (pwcs_model.h).
// A flight's states at its first time and at its camera epochs, with what
// each epoch sees; with the camera centres of every observation (StateEpoch's
// r_bc) the measurements are bearings (pixel tracks): the time-varying TOM
// has bearing rows, the dictionary `scale`, and no PWCS analysis applies.
struct ObservedFlight {
  std::string name;
  std::string camera;
  std::string source;
  StateEpoch first;
  std::vector<StateEpoch> epochs;
  bool bearing_only() const { return !epochs.empty() && !epochs.front().r_bc.empty(); }
  std::vector<int> landmark_ids;
  std::vector<Eigen::Vector3d> landmarks_n;
  Eigen::Vector3d g_n = GravityNav(9.81);
  std::vector<TimeNs> segment_boundaries;
  std::string segments_source;
};

StatusOr<ObservabilityReport> AnalyzeObservability(const ObservedFlight& flight, const ObservabilityOptions& options);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_OBSERVABILITY_ANALYSIS_H_
