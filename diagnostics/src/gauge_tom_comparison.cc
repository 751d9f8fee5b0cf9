#include "gauge_tom_comparison.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>

#include <Eigen/SVD>

#include "obslam/core/pwcs_model.h"
#include "obslam/core/pwcs_segmentation.h"
#include "obslam/core/text_table.h"
#include "obslam/diagnostics/landmark_eliminated_tom.h"
#include "obslam/diagnostics/numerical_rank.h"
#include "obslam/diagnostics/observed_flight.h"
#include "obslam/diagnostics/pwcs_observability.h"
#include "obslam/diagnostics/subspace.h"
#include "obslam/diagnostics/time_varying_observability.h"
#include "obslam/solver/linear_error_state_problem.h"

namespace obslam::internal {

namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Orthonormal basis of the rows `rows` of N (its restriction), by SVD.
Eigen::MatrixXd Restrict(const Eigen::MatrixXd& N, const std::vector<int>& rows) {
  Eigen::MatrixXd R(static_cast<Eigen::Index>(rows.size()), N.cols());
  for (std::size_t i = 0; i < rows.size(); ++i) R.row(static_cast<Eigen::Index>(i)) = N.row(rows[i]);
  if (R.cols() == 0) return R;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeThinU);
  Eigen::Index rank = 0;
  while (rank < svd.singularValues().size() && svd.singularValues()[rank] > 1e-8) ++rank;
  return svd.matrixU().leftCols(rank);
}

// Rows (x_0, landmarks) of the data columns, in TOM order; with `bias`, the
// bias block's six after x_0's nine.
std::vector<int> TomRowsOfData(const GaugeCoordinates& c, const JacobianBlock* bias = nullptr) {
  std::vector<int> rows(c.layout_column.begin(), c.layout_column.begin() + 9);
  if (bias != nullptr) rows.insert(rows.end(), bias->columns.begin(), bias->columns.end());
  rows.insert(rows.end(), c.layout_column.begin() + 9 * c.layout.vehicle_states, c.layout_column.end());
  return rows;
}

// A null space's spectrum: singular values over sigma_1, ascending, of which
// the first `nullity` are null; empty when the null space compared is not
// the whole one (the restriction lost directions).
struct NullSpectrum {
  Eigen::VectorXd ascending;
  int nullity = 0;
};

NullSpectrum SpectrumOf(const JacobianNullSpace& data, int restricted_nullity) {
  if (restricted_nullity != data.nullity() || data.sigma_max <= 0.0) return {};
  return {data.smallest_singular_values / data.sigma_max, data.nullity()};
}

// An eliminated TOM's singular values are its reduced vehicle block's
// (landmark_eliminated_tom.h): they hold the vehicle's null directions, not
// the landmark depths that each landmark's own rays decide.
NullSpectrum SpectrumOf(const RankResult& tom, const RankOptions& options) {
  const auto n = static_cast<int>(tom.singular_values.size());
  if (n == 0 || tom.singular_values[0] <= 0.0) return {};
  const int nullity = n == tom.columns ? tom.nullity() : n - DecideRank(tom.singular_values, options).rank;
  return {tom.singular_values.reverse() / tom.singular_values[0], nullity};
}

// The dimensions a description gives to landmarks (whole or their depths).
int LandmarkDimensions(const NullSpaceDescription& d) {
  int dimensions = 0;
  for (std::size_t i = 0; i < d.gauges.size(); ++i) {
    if (d.gauge_is_landmark[i]) dimensions += d.gauge_dimensions[i];
  }
  return dimensions;
}

// TomComparison's agree_exact and near_tolerance, when the nullities differ.
void CompareExactNullSpaces(const NullSpectrum& jacobian, const NullSpectrum& tom, const std::string& tom_name,
                            double min_gap, TomComparison* out) {
  out->agree_exact = out->agree;
  if (out->agree || out->max_principal_angle_rad >= kSubspacesAgreeRad) return;
  const bool jacobian_more = out->jacobian_nullity > out->tom_nullity;
  const NullSpectrum& more = jacobian_more ? jacobian : tom;
  const int extra = std::abs(out->jacobian_nullity - out->tom_nullity);
  const ToleranceSplit split = SplitNullAbove(more.ascending, more.nullity, extra, min_gap);
  if (!split.found) return;
  out->agree_exact = true;
  out->near_tolerance = {extra, jacobian_more ? "the Jacobian" : "the " + tom_name, split.values, split.gap};
}

// With `biases`, the columns are (x_0, the constant bias block, landmarks) and
// the dictionary has the bias entries too (gauge_directions.h).
void Compare(const Eigen::MatrixXd& jacobian, const NullSpectrum& jacobian_spectrum, const RankResult& tom,
             const GaugeCoordinates& c, const GaugeOptions& options, const std::string& tom_name, TomComparison* out,
             bool biases = false, const Eigen::Vector3d& g_n = Eigen::Vector3d::Zero()) {
  out->computed = true;
  out->jacobian_nullity = static_cast<int>(jacobian.cols());
  out->tom_nullity = tom.nullity();
  out->tom_rank = tom.rank;
  out->tom_weak = tom.weak;
  out->tom_columns = tom.columns;
  out->tom_gap = tom.gap;
  // (The Jacobian's basis holds its zero columns' axes: the TOM's, formed, are as large.)
  out->max_principal_angle_rad = MaxPrincipalAngle(jacobian, tom.NullBasis());
  out->agree = out->jacobian_nullity == out->tom_nullity && out->max_principal_angle_rad < kSubspacesAgreeRad;
  const StateLayout layout{1, c.layout.landmark_ids, biases};
  std::vector<GaugeDirection> dictionary = GaugeDictionary(layout, c.states.front(), c.bearing_only);
  if (biases) {
    for (GaugeDirection& g : BiasDirections(c.states.front(), g_n)) dictionary.push_back(std::move(g));
  }
  const NullSpaceColumns columns = NullSpaceColumns::Of(layout);
  out->jacobian_description = DescribeNullSpace(dictionary, jacobian, {}, columns, options.angle_tolerance_rad);
  out->tom_description =
      DescribeNullSpace(dictionary, tom.null_space, tom.null_axes, columns, options.angle_tolerance_rad);
  // The TOM's spectrum speaks for its extra null directions only when they
  // are the vehicle's: landmark depths are decided landmark by landmark.
  const bool tom_landmarks_extra = out->tom_nullity > out->jacobian_nullity &&
                                   LandmarkDimensions(out->tom_description) >
                                       LandmarkDimensions(out->jacobian_description);
  const RankOptions rank{options.null_space.relative_tolerance, options.null_space.min_gap};
  CompareExactNullSpaces(jacobian_spectrum, tom_landmarks_extra ? NullSpectrum{} : SpectrumOf(tom, rank), tom_name,
                         options.null_space.min_gap, out);
  const auto contains = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  const std::vector<std::string>& in_jacobian = out->jacobian_description.gauges;
  const std::vector<std::string>& in_tom = out->tom_description.gauges;
  for (const std::string& g : in_jacobian) {
    if (!contains(in_tom, g)) out->differences.push_back(g + ": free in the Jacobian, observable in the " + tom_name);
  }
  for (std::size_t i = 0; i < in_tom.size(); ++i) {
    const std::string& g = in_tom[i];
    if (contains(in_jacobian, g)) continue;
    // A landmark's own rays decide its depth in the TOM, relative to their
    // largest singular value; the Jacobian relative to the whole problem's.
    const bool depth = out->tom_description.gauge_is_landmark[i] && out->tom_description.gauge_dimensions[i] < 3;
    out->differences.push_back(g + ": free in the " + tom_name + ", fixed in the Jacobian" +
                               (depth ? " (the landmark's rays at the estimate are parallel to the rank tolerance: "
                                        "little parallax, or a depth the solve sent far out)"
                                      : ""));
  }
  if (!out->agree_exact && out->differences.empty()) {
    out->differences.push_back("the null spaces differ (nullity " + std::to_string(out->jacobian_nullity) + " vs " +
                               std::to_string(out->tom_nullity) + ", largest principal angle " +
                               FormatG(out->max_principal_angle_rad, 2) + " rad) in unnamed directions");
  }
}

// Per keyframe: the layout landmarks it observes.
std::vector<std::vector<int>> SeenAt(const SmootherProblem& p, const GaugeCoordinates& c) {
  std::vector<std::vector<int>> seen(static_cast<std::size_t>(p.num_keyframes()));
  for (const SmootherProblem::BodyObservation& o : p.body_observations()) {
    const int l = c.layout_landmark_of[static_cast<std::size_t>(o.landmark)];
    if (l >= 0) seen[static_cast<std::size_t>(o.keyframe)].push_back(l);
  }
  return seen;
}

// "[0.0 s, 30.0 s, f_n (0, 0, 9.81)] ...": start (from the first keyframe),
// duration and specific force of each segment.
std::string DescribeSegments(const PwcsModel& model) {
  std::string text;
  double start = 0.0;
  for (const PwcsSegment& s : model.segments) {
    text += (text.empty() ? "" : " ") + std::string("[") + FormatF(start, 1) + " s, " + FormatF(s.duration_s, 1) +
            " s, f_n (" + FormatG(s.f_n.x(), 3) + ", " + FormatG(s.f_n.y(), 3) + ", " + FormatG(s.f_n.z(), 4) + ")]";
    start += s.duration_s;
  }
  return text;
}

// The PWCS model of the estimate: fixed-length segments when asked, else
// segments found in the nav-frame specific force of the IMU log (between
// keyframes: changes closer than a keyframe interval merge).
PwcsModel PwcsOfEstimate(SmootherProblem* p, const GaugeCoordinates& c, const std::vector<std::vector<int>>& seen_at,
                         const GaugeOptions& options, std::string* described) {
  std::vector<TimeNs> times;
  std::vector<Eigen::Matrix3d> C_nb;
  for (int k = 0; k < p->num_keyframes(); ++k) {
    times.push_back(p->keyframe_time(k));
    C_nb.push_back(c.states[static_cast<std::size_t>(k)].C_nb);
  }
  const Eigen::Vector3d g_n = GravityNav(p->gravity());
  PwcsModel model;
  if (options.pwcs_segment_s > 0.0) {
    model = MakePwcsModelFromStates(times, c.states, seen_at, c.landmarks_n, g_n, options.pwcs_segment_s);
    *described = "segments of " + FormatG(options.pwcs_segment_s, 3) + " s: ";
  } else {
    SegmentationOptions segmentation;
    segmentation.sigma = p->dataset().config.imu.accel_noise;
    const std::vector<FoundSegment> found =
        FindSpecificForceSegments(SpecificForceInNav(p->dataset().imu, times, C_nb, p->Biases(0)), segmentation);
    std::vector<TimeNs> boundaries;
    for (std::size_t i = 1; i < found.size(); ++i) boundaries.push_back(found[i].start_ns);
    model = MakePwcsModelFromStates(times, c.states, seen_at, c.landmarks_n, g_n, boundaries);
    *described = "segments found in the specific force (" + std::to_string(found.size()) + " change-point segments";
    if (found.size() != model.segments.size()) *described += ", merged between keyframes";
    *described += "): ";
  }
  *described += DescribeSegments(model);
  return model;
}

}  // namespace

Status CompareWithToms(SmootherProblem* p, const GaugeCoordinates& c, const Eigen::MatrixXd& N,
                       const GaugeOptions& options, GaugeReport* report) {
  const Eigen::MatrixXd restricted = Restrict(N, TomRowsOfData(c));
  const Eigen::Vector3d g_n = GravityNav(p->gravity());
  const RankOptions rank{options.null_space.relative_tolerance, options.null_space.min_gap};
  if (options.compare_tom) {
    const auto t = std::chrono::steady_clock::now();
    const std::vector<StateEpoch> epochs =
        ProblemEpochs(*p, [&](int l) { return c.layout_landmark_of[static_cast<std::size_t>(l)]; });
    LandmarkEliminatedTom tom(c.layout.num_landmarks());
    AppendTimeVaryingTomRows({p->keyframe_time(0), c.states.front(), {}, {}}, epochs, c.landmarks_n, g_n,
                             AttitudeSign::kConsistent, &tom);
    Compare(restricted, SpectrumOf(report->data, static_cast<int>(restricted.cols())), tom.Analyze(rank), c, options,
            "time-varying TOM", &report->time_varying);
    report->time_varying.against = "time-varying TOM at the estimate";
    report->time_varying.seconds = Seconds(t);
    if (p->bias_mode() == BiasMode::kConstant && !c.data.biases.empty() && c.data.biases.front().offset >= 0) {
      const auto tb = std::chrono::steady_clock::now();
      BiasedLandmarkEliminatedTom biased(c.layout.num_landmarks());
      AppendBiasedTimeVaryingTomRows({p->keyframe_time(0), c.states.front(), {}, {}}, epochs, c.landmarks_n, g_n, &biased);
      const Eigen::MatrixXd with_bias = Restrict(N, TomRowsOfData(c, &c.data.biases.front()));
      Compare(with_bias, SpectrumOf(report->data, static_cast<int>(with_bias.cols())), biased.Analyze(rank), c,
              options, "time-varying TOM with biases", &report->time_varying_biases, /*biases=*/true, g_n);
      report->time_varying_biases.against = "time-varying TOM with constant bias errors at the estimate";
      report->time_varying_biases.seconds = Seconds(tb);
    }
  }
  if (!options.compare_pwcs && !options.linear_model) return Status::Ok();
  if (c.bearing_only) {
    const char* const why = "the paper's PWCS model has relative-position measurements only, not bearings";
    if (options.compare_pwcs) report->pwcs.skipped = why;
    if (options.linear_model) report->linear_model.skipped = why;
    return Status::Ok();
  }
  const std::vector<std::vector<int>> seen_at = SeenAt(*p, c);
  const auto t = std::chrono::steady_clock::now();
  std::string segments;
  const PwcsModel model = PwcsOfEstimate(p, c, seen_at, options, &segments);
  LandmarkEliminatedTom tom(c.layout.num_landmarks());
  AppendPwcsTomRows(model, PwcsOptions{}, &tom);
  const RankResult pwcs = tom.Analyze(rank);
  if (options.compare_pwcs) {
    Compare(restricted, SpectrumOf(report->data, static_cast<int>(restricted.cols())), pwcs, c, options, "PWCS TOM",
            &report->pwcs);
    report->pwcs.against = "the paper's PWCS TOM of the estimate (" + std::to_string(model.segments.size()) +
                           " segment" + (model.segments.size() == 1 ? "" : "s") + ")";
    report->pwcs.segments = segments;
    report->pwcs.seconds = Seconds(t);
  }
  if (options.linear_model) {
    const auto tl = std::chrono::steady_clock::now();
    std::vector<TimeNs> times;
    for (int k = 0; k < p->num_keyframes(); ++k) times.push_back(p->keyframe_time(k));
    const double period =
        ToSeconds(times.back() - times.front()) / std::max<double>(1.0, static_cast<double>(times.size() - 1));
    std::unique_ptr<LinearErrorStateProblem> linear = LinearErrorStateProblem::Build(model, period);
    StatusOr<JacobianNullSpace> n =
        ComputeJacobianNullSpace(StackedJacobian(&linear->problem(), linear->parameter_blocks()), options.null_space);
    if (!n.ok()) return Status::Error("linear error-state problem: " + n.status().message());
    std::vector<int> rows = {0, 1, 2, 3, 4, 5, 6, 7, 8};
    for (int i = 0; i < 3 * linear->num_landmarks(); ++i) rows.push_back(9 * linear->num_states() + i);
    const Eigen::MatrixXd linear_null = Restrict(n.value().basis, rows);
    Compare(linear_null, SpectrumOf(n.value(), static_cast<int>(linear_null.cols())), pwcs, c, options, "PWCS TOM",
            &report->linear_model);
    report->linear_model.against = "the PWCS TOM (linear error-state batch problem, " +
                                   std::to_string(linear->num_states()) + " states)";
    report->linear_model.seconds = Seconds(tl);
  }
  return Status::Ok();
}

}  // namespace obslam::internal
