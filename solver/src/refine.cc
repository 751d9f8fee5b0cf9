#include "obslam/solver/refine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "obslam/core/chi_square.h"
#include "obslam/core/enum_names.h"
#include "obslam/core/resident_memory.h"
#include "obslam/solver/pixel_track_warnings.h"
#include "information_at_solution.h"
#include "noise_estimation.h"
#include "refine_rounds.h"

namespace obslam {

namespace {
constexpr std::pair<NoiseModel, const char*> kNoiseModels[] = {{NoiseModel::kStated, "stated"},
                                                               {NoiseModel::kEstimated, "estimated"}};
}  // namespace

std::string ToString(NoiseModel model) { return EnumName(model, kNoiseModels); }
bool FromString(std::string_view text, NoiseModel* model) { return LookupEnumName(text, kNoiseModels, model); }

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The rounds' negligible cost change (SmootherOptions; chi-square / 2): what
// a round's solution decides — the variance factors, of chi-square ~1e5 on
// EuRoC with a standard deviation of ~400, and each track's chi-square test —
// does not see a change this small, while a round whose weights are still
// wrong converges linearly (large residuals: Gauss-Newton's neglected
// curvature) over tens of iterations each lowering the cost by less (EuRoC
// monocular, first round: 18 iterations to 1e-2, 10 to 0.1).
constexpr double kRoundCostChange = 0.1;

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// "b_a_x (97%), b_a_y (97%)": the components whose share is in [low, high).
std::string ComponentsWithShare(const std::array<double, 6>& share, double low, double high) {
  std::string out;
  for (std::size_t i = 0; i < share.size(); ++i) {
    if (share[i] < low || share[i] >= high) continue;
    char item[64];
    std::snprintf(item, sizeof(item), "%s%s (%.0f%%)", out.empty() ? "" : ", ", kBiasComponentNames[i], 100.0 * share[i]);
    out += item;
  }
  return out;
}

// RefineResult::bias_prior_share, and the warnings naming the components the
// data leave to the prior, or share with it.
void ReportBiasesHeldByPrior(const SmootherProblem& p, const MarginalCovariances& c, RefineResult* r) {
  if (p.bias_mode() == BiasMode::kNone || c.biases.empty()) return;
  const BiasPriorSpec prior = p.dataset().config.bias_prior_or_default();
  std::array<double, 6> share{};
  for (std::size_t i = 0; i < share.size(); ++i) {
    const double prior_std = std::sqrt(i < 3 ? prior.accel_var : prior.gyro_var);
    const Eigen::Index j = static_cast<Eigen::Index>(i);
    share[i] = std::sqrt(std::max(0.0, c.biases.front()(j, j))) / prior_std;
  }
  r->bias_prior_share = share;
  const std::string held = ComponentsWithShare(share, kHeldByPriorShare, kInf);
  if (!held.empty()) {
    r->warnings.push_back("held by the bias prior only (their standard deviation, as a share of the prior's): " + held +
                          "; the data do not observe them (at constant attitude the accelerometer bias across gravity "
                          "trades against roll and pitch; an attitude change observes it)");
  }
  const std::string shared = ComponentsWithShare(share, kObservedShare, kHeldByPriorShare);
  if (!shared.empty()) {
    r->warnings.push_back("partly held by the bias prior (standard deviation between 50% and 90% of the prior's, no "
                          "clear call): " + shared);
  }
}
}  // namespace

namespace internal {

namespace {

// A solve after `first`, reported with the work of both and the
// initialisation of the first.
SolveReport AfterFirst(const SolveReport& first, SolveReport solve) {
  if (solve.initialization == SmootherInitialization::kNone) {
    solve.initialization = first.initialization;
    solve.initialization_note = first.initialization_note;
    solve.aligned = first.aligned;
  }
  solve.iterations += first.iterations;
  solve.initialization_iterations += first.initialization_iterations;
  solve.initialization_s += first.total_s;
  solve.total_s += first.total_s;
  solve.warnings.insert(solve.warnings.begin(), first.warnings.begin(), first.warnings.end());
  return solve;
}

}  // namespace

bool SolveAgain(std::unique_ptr<SmootherProblem> again, const RefineOptions& options, const std::string& why,
                RefineResult* r) {
  const SolveReport& first = r->solve;
  SolveReport solve = AfterFirst(first, Solve(options.smoother, again.get()));
  if (!solve.converged) {
    SolveReport kept = first;
    kept.iterations = solve.iterations;
    kept.total_s = solve.total_s;
    kept.warnings.push_back("solving again " + why + " did not converge (" + solve.termination +
                            "); the solution before is kept");
    r->solve = std::move(kept);
    return false;
  }
  r->problem = std::move(again);
  r->solve = std::move(solve);
  return true;
}

bool SolveOn(const RefineOptions& options, const std::string& why, RefineResult* r) {
  SmootherOptions on = options.smoother;
  on.initialization = SmootherInitialization::kNone;
  on.forecast_cost_change = 0.0;  // no check follows
  r->solve = AfterFirst(r->solve, Solve(on, r->problem.get()));
  if (!r->solve.converged) {
    r->solve.warnings.push_back("solving on " + why + " did not converge (" + r->solve.termination + ")");
  }
  return r->solve.converged;
}

double ConvergedBelow(const SmootherOptions& options, double cost) {
  return std::max(std::min(options.negligible_cost_change, 1e-6 * cost), options.function_tolerance * cost);
}

StatusOr<std::unique_ptr<InformationAtSolution>> SettledInformation(const RefineOptions& options,
                                                                    std::unique_ptr<InformationAtSolution> at,
                                                                    RefineResult* r) {
  const int threads = options.smoother.num_threads;
  if (at && !at->IsAt(*r->problem)) at.reset();
  if (!at) {
    StatusOr<std::unique_ptr<InformationAtSolution>> info = InformationAtSolution::Compute(r->problem.get(), threads);
    if (!info.ok()) return info;
    at = std::move(info).value();
  }
  if (at->shift() > 0.0) return at;  // no Gauss-Newton decrease to judge by
  const double decrease = at->GaussNewtonDecrease();
  const double tolerance = ConvergedBelow(options.smoother, at->cost());
  char reason[240];
  if (decrease < tolerance) {
    std::snprintf(reason, sizeof(reason),
                  "CONVERGENCE: the Gauss-Newton step from the solution lowers the cost (chi-square / 2) by %.2g, "
                  "below the tolerance %g",
                  decrease, tolerance);
    r->solve.termination = reason;
    r->solve.converged = true;
    if (options.smoother.progress) std::fprintf(stderr, "refine: %s\n", reason);
    return at;
  }
  bool settled = false;
  if (StatusOr<double> cost = at->TakeGaussNewtonStep(r->problem.get()); cost.ok()) {
    const double lowered = at->cost() - cost.value();
    if (lowered > 0.0) {
      ++r->solve.iterations;
      r->solve.final_cost = cost.value();
      const double forecast = std::abs(lowered - decrease);  // the step's model error
      settled = forecast < tolerance;
      if (settled) {
        std::snprintf(reason, sizeof(reason),
                      "CONVERGENCE: the Gauss-Newton step from the solution, taken from its factor, lowered the cost "
                      "(chi-square / 2) by %.3g; the next is forecast to lower it by %.2g, below the tolerance %g",
                      lowered, forecast, tolerance);
        r->solve.termination = reason;
        r->solve.converged = true;
        if (options.smoother.progress) std::fprintf(stderr, "refine: %s\n", reason);
      }
    } else {
      at->Restore(r->problem.get());
    }
  }
  at.reset();  // no longer at the solution; its memory is the next factorization's
  if (!settled) SolveOn(options, "from a solution whose Gauss-Newton step was not below the tolerance", r);
  return InformationAtSolution::Compute(r->problem.get(), threads);
}

}  // namespace internal

using internal::SolveAgain;

namespace {

bool Pixels(const Dataset& dataset) { return dataset.config.camera.model == CameraModel::kPinhole; }

// A consistent track fails OutlierTracks' test with probability
// 1 - kOutlierTrackProbability (3 of EuRoC's 3,000); a track displaced by
// 10 px at 1 px noise has a chi-square of 100 per pixel.
constexpr double kOutlierTrackProbability = 0.999;

}  // namespace

namespace internal {

TrackTest OutlierTracks(const SmootherProblem& p) {
  if (!Pixels(p.dataset())) return {};
  std::map<int, std::pair<double, int>> chi_square;  // landmark index -> (sum |r|^2, pixels)
  for (FactorKind kind : {FactorKind::kLandmark, FactorKind::kPropagatedObservation, FactorKind::kKnownLandmark}) {
    for (ceres::ResidualBlockId id : p.factors(kind)) {
      std::vector<double*> blocks;
      p.problem().GetParameterBlocksForResidualBlock(id, &blocks);
      double residuals[2];
      double cost = 0.0;
      if (!p.problem().EvaluateResidualBlock(id, false, &cost, residuals, nullptr)) continue;
      auto& [sum, pixels] = chi_square[p.LandmarkOf(blocks.back())];
      sum += residuals[0] * residuals[0] + residuals[1] * residuals[1];
      ++pixels;
    }
  }
  TrackTest test;
  double total = 0.0;
  int total_dof = 0;
  for (const auto& [l, sum_pixels] : chi_square) {
    const auto [sum, pixels] = sum_pixels;
    const int dof = std::max(1, 2 * pixels - (p.landmark_known(l) ? 0 : 3));
    if (sum > ChiSquareQuantile(kOutlierTrackProbability, dof)) {
      test.outliers.insert(p.landmark_id(l));
      test.outlier_chi_square_per_dof[p.landmark_id(l)] = sum / dof;
    }
    total += sum;
    total_dof += dof;
  }
  test.tracks = static_cast<int>(chi_square.size());
  test.chi_square_per_dof = total_dof > 0 ? total / total_dof : 0.0;
  return test;
}

std::set<int> TrackTest::Clear(double camera_variance_factor) const {
  const double threshold = kClearOutlierChiSquare * std::max(1.0, camera_variance_factor);
  std::set<int> clear;
  for (const auto& [id, per_dof] : outlier_chi_square_per_dof) {
    if (per_dof > threshold) clear.insert(id);
  }
  return clear;
}

std::set<int> SlotsOf(const SmootherProblem& p, const std::set<int>& ids) {
  std::set<int> slots;
  for (int l = 0; l < p.num_landmarks(); ++l) {
    if (ids.count(p.landmark_id(l)) > 0) slots.insert(l);
  }
  return slots;
}

// The dataset without the pixels of `tracks`.
Dataset WithoutTracks(const Dataset& dataset, const std::set<int>& tracks) {
  Dataset kept = dataset;
  std::vector<PixelObservation>& pixels = kept.pixel_observations;
  pixels.erase(std::remove_if(pixels.begin(), pixels.end(),
                              [&](const PixelObservation& o) { return tracks.count(o.track_id) > 0; }),
               pixels.end());
  return kept;
}

}  // namespace internal

using internal::kMaxOutlierShare;
using internal::OutlierTracks;
using internal::TrackTest;
using internal::WithoutTracks;

namespace {

// The pixel tracks at the solution: solves again, from it, with every track
// that it triangulates (the strapdown INS of the initial trajectory drifts
// within seconds, so some tracks triangulate only from the solution) and
// without the outlier tracks (OutlierTracks), when either changes the
// problem. Outliers pull the first solution, and with it the residuals of
// good tracks near them, so the tracks are judged again at each new solution
// (all of them, triangulated anew from it), up to kOutlierRounds times, until
// neither the outliers nor the tracks change (EuRoC V1_02 stereo with 5% of
// its tracks displaced: 166 of 172 rejected, RMSE 3.8 cm against 3.6 cm
// without them; README). When more than kMaxOutlierShare of the tracks fail
// at the first solution, no round rejects any. The noise rounds before this
// rebuild from their solutions too, which triangulates the new tracks as
// well; without noise rounds this is where they join. r's problem is built
// from `dataset` less the tracks `rejected` (the noise rounds' clear
// outliers): those are judged again with the rest, taken back when they
// pass. Returns in *changed whether it solved again.
constexpr int kOutlierRounds = 3;

// How many pixels of `dataset` the tracks `tracks` have.
std::size_t PixelsOf(const Dataset& dataset, const std::set<int>& tracks) {
  return static_cast<std::size_t>(std::count_if(dataset.pixel_observations.begin(), dataset.pixel_observations.end(),
                                                [&](const PixelObservation& o) { return tracks.count(o.track_id) > 0; }));
}

// The landmark ids of p's tracks.
std::set<int> TrackIds(const SmootherProblem& p) {
  std::set<int> ids;
  for (int l = 0; l < p.num_landmarks(); ++l) ids.insert(p.landmark_id(l));
  return ids;
}

// How many tracks of `all` (built from r's solution with every track) r's
// problem does not hold and are not `rejected`.
int JoiningTracks(const SmootherProblem& all, const RefineResult& r, const std::set<int>& rejected) {
  const std::set<int> held = TrackIds(*r.problem);
  int joining = 0;
  for (int l = 0; l < all.num_landmarks(); ++l) {
    const int id = all.landmark_id(l);
    joining += held.count(id) == 0 && rejected.count(id) == 0 ? 1 : 0;
  }
  return joining;
}

// RefineResult::rejected_track_ids, and the warning, for the tracks r's
// problem was solved without.
Status ReportRejected(const Dataset& dataset, const std::set<int>& rejected, RefineResult* r) {
  if (rejected.empty()) return Status::Ok();
  r->rejected_track_ids.assign(rejected.begin(), rejected.end());
  r->solve.warnings.push_back(std::to_string(rejected.size()) + " of " +
                              std::to_string(r->problem->num_landmarks() + static_cast<int>(rejected.size())) +
                              " pixel tracks rejected as outliers after convergence (" +
                              std::to_string(PixelsOf(dataset, rejected)) +
                              " pixels; chi-square above its 99.9% point) and the problem solved without them");
  return Status::Ok();
}

Status SettlePixelTracks(const Dataset& dataset, const RefineOptions& options, internal::NoiseEstimation* noise,
                         std::set<int> rejected, RefineResult* r, bool* changed) {
  *changed = false;
  if (!Pixels(dataset) || !r->solve.converged) return Status::Ok();
  std::unique_ptr<SmootherProblem> all;  // every track, triangulated from the current solution
  int joining = 0;
  if (r->problem->untriangulated_tracks() > 0 || !rejected.empty()) {
    StatusOr<std::unique_ptr<SmootherProblem>> built = SmootherProblem::Build(dataset, options.smoother, r->problem.get());
    if (!built.ok() && rejected.empty()) return built.status();
    if (!built.ok()) {
      // The rounds' build without them held; the solution stays as it is.
      r->solve.warnings.push_back(std::to_string(rejected.size()) +
                                  " pixel tracks left out by the noise rounds (clear outliers) could not be judged "
                                  "again: " + built.status().message());
      return ReportRejected(dataset, rejected, r);
    }
    all = std::move(built).value();
    joining = JoiningTracks(*all, *r, rejected);
  }
  bool judge = options.reject_outlier_tracks;
  TrackTest first;
  if (judge) first = OutlierTracks(rejected.empty() ? *r->problem : *all);
  if (first.outliers.size() > kMaxOutlierShare * first.tracks) {
    char text[320];
    std::snprintf(text, sizeof(text),
                  "%zu of %d pixel tracks fail the outlier test (chi-square per degree of freedom %.3g): the "
                  "pixel noise of dataset.yaml (%g px) looks too small for these residuals; none rejected",
                  first.outliers.size(), first.tracks, first.chi_square_per_dof, dataset.config.camera.pixel_noise);
    r->solve.warnings.push_back(text);
    first.outliers.clear();
    judge = false;  // the noise, not the tracks: no round rejects any
  }
  if (first.outliers == rejected && joining == 0) return ReportRejected(dataset, rejected, r);
  if (options.smoother.progress && joining > 0) {
    std::fprintf(stderr, "refine: %d more tracks triangulate from the solution (the problem holds %d)%s\n", joining,
                 r->problem->num_landmarks(), first.outliers.empty() ? "; solving again" : "");
  }
  std::set<int> outliers = first.outliers;
  for (int round = 0; round < kOutlierRounds && (outliers != rejected || joining > 0); ++round) {
    noise->DropInformation();  // not at the next solution; its memory is the build's and the solve's
    std::unique_ptr<SmootherProblem> again;
    if (outliers.empty() && all) {
      again = std::move(all);  // the same build
    } else {
      all.reset();
      const Dataset kept = WithoutTracks(dataset, outliers);
      StatusOr<std::unique_ptr<SmootherProblem>> built = SmootherProblem::Build(kept, options.smoother, r->problem.get());
      if (!built.ok()) {
        // Some keyframe saw only outlier tracks: keep the solution as it is.
        r->solve.warnings.push_back(std::to_string(outliers.size()) +
                                    " pixel tracks are outliers (chi-square above its 99.9% point) but the problem "
                                    "keeps the " + std::to_string(rejected.size()) + " it was solved without: " +
                                    built.status().message());
        break;
      }
      again = std::move(built).value();
    }
    if (options.smoother.progress && !outliers.empty()) {
      std::fprintf(stderr, "refine: %zu tracks judged outliers (%zu pixels); solving without them\n",
                   outliers.size(), PixelsOf(dataset, outliers));
    } else if (options.smoother.progress && !rejected.empty()) {
      std::fprintf(stderr, "refine: the %zu tracks left out before pass the outlier test; solving with them\n",
                   rejected.size());
    }
    const std::string why = outliers.empty() ? "with the tracks triangulated from the solution"
                                             : "without " + std::to_string(outliers.size()) + " outlier tracks";
    if (!SolveAgain(std::move(again), options, why, r)) break;
    *changed = true;
    rejected = outliers;
    joining = 0;
    if (!judge && r->problem->untriangulated_tracks() == 0) break;
    StatusOr<std::unique_ptr<SmootherProblem>> built = SmootherProblem::Build(dataset, options.smoother, r->problem.get());
    if (!built.ok()) break;
    all = std::move(built).value();
    joining = JoiningTracks(*all, *r, rejected);
    if (judge) outliers = OutlierTracks(*all).outliers;
    if (round + 1 == kOutlierRounds && (outliers != rejected || joining > 0)) {
      r->solve.warnings.push_back("the pixel tracks had not settled after " + std::to_string(kOutlierRounds) +
                                  " rounds: " + std::to_string(outliers.size()) +
                                  " fail the outlier test at the final solution, " + std::to_string(rejected.size()) +
                                  " are rejected, " + std::to_string(joining) +
                                  " more triangulate from it and are left out");
    }
  }
  return ReportRejected(dataset, rejected, r);
}


// The final solve, from the last round's solution, to options' tolerances.
// With `at` (the information wanted at the solution): internal::
// SettledInformation, which leaves `at` at the final solution (null when it
// fails: AtSolution then computes it again and reports why). Without it, or
// with a shifted factor (no Gauss-Newton decrease to judge by): Ceres'.
void Polish(const RefineOptions& options, std::unique_ptr<internal::InformationAtSolution>* at, RefineResult* r) {
  if (!r->solve.converged || options.smoother.negligible_cost_change >= kRoundCostChange) return;
  if (!*at || (*at)->shift() > 0.0) {
    at->reset();  // not at the new solution; the solve needs its memory
    internal::SolveOn(options, "to the final tolerances", r);
    return;
  }
  StatusOr<std::unique_ptr<internal::InformationAtSolution>> settled =
      internal::SettledInformation(options, std::move(*at), r);
  if (settled.ok()) *at = std::move(settled).value();
}

// The covariances (options.covariance) and the noise check at r's solution,
// from one factorization: `last` when the final solve took no step from where
// it was computed. The covariances' seconds include the factorization's,
// wherever it was computed (summary.json: times_s).
void AtSolution(const RefineOptions& options, std::unique_ptr<internal::InformationAtSolution> last,
                bool check_noise, RefineResult* r) {
  if (last && !last->IsAt(*r->problem)) last.reset();
  if (!last) {
    StatusOr<std::unique_ptr<internal::InformationAtSolution>> info =
        internal::InformationAtSolution::Compute(r->problem.get(), options.smoother.num_threads);
    if (!info.ok()) {
      if (options.covariance) r->covariance_error = info.status().message();
      if (check_noise) r->noise_error = info.status().message();
      return;
    }
    last = std::move(info).value();
  }
  const double factor_s = last->seconds();
  if (options.covariance) {
    StatusOr<MarginalCovariances> cov = internal::MarginalCovariancesAt(r->problem.get(), *last, {}, nullptr);
    if (cov.ok()) {
      r->covariances = std::move(cov).value();
      r->covariances->seconds += factor_s;
    } else {
      r->covariance_error = cov.status().message();
    }
  }
  if (check_noise) {
    const auto fit_start = std::chrono::steady_clock::now();
    r->noise = internal::FitNoise(*r->problem, *last, {});
    r->noise->seconds = Since(fit_start) + (r->covariances ? 0.0 : factor_s);
  }
}

}  // namespace

StatusOr<RefineResult> Refine(const Dataset& dataset, const RefineOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RefineResult r;
  r.noise_model = options.noise_model;
  r.threads = options.smoother.num_threads;
  PhaseMemory memory(options.memory_per_phase);
  StatusOr<std::unique_ptr<SmootherProblem>> built = SmootherProblem::Build(dataset, options.smoother);
  if (!built.ok()) return built.status();
  r.problem = std::move(built).value();
  r.build_s = Since(start);
  memory.End(kRefinePhases[0]);
  // Every solve before the last one at the final weights and tracks stops
  // at the looser kRoundCostChange: its solution only decides the next round.
  RefineOptions rounds = options;
  rounds.smoother.negligible_cost_change = std::max(options.smoother.negligible_cost_change, kRoundCostChange);
  r.solve = Solve(rounds.smoother, r.problem.get());
  memory.End(kRefinePhases[1]);
  // The dataset with the noise the final solution weights by.
  // Outlier tracks distort the solution and with it the IMU's residuals, so
  // the noise is estimated again once they are rejected.
  Dataset weighted = dataset;
  const bool estimate_noise = options.noise_model == NoiseModel::kEstimated;
  internal::NoiseEstimation noise;
  std::set<int> rejected;  // the noise rounds' clear outliers
  const bool judge_in_rounds = options.reject_outlier_tracks && Pixels(dataset);
  // The noise rounds check each solution's Gauss-Newton decrease at their
  // own tolerance (SettledInformation), so their solves may stop on the
  // forecast.
  RefineOptions noise_rounds = rounds;
  noise_rounds.smoother.forecast_cost_change = rounds.smoother.negligible_cost_change;
  if (estimate_noise) {
    if (Status s = noise.Run(noise_rounds, &weighted, &r, judge_in_rounds ? &rejected : nullptr); !s.ok()) return s;
  }
  bool tracks_changed = false;
  if (Status s = SettlePixelTracks(weighted, rounds, &noise, rejected, &r, &tracks_changed); !s.ok()) return s;
  if (estimate_noise && tracks_changed) {
    weighted = WithoutTracks(weighted, {r.rejected_track_ids.begin(), r.rejected_track_ids.end()});
    noise.Restart();
    if (Status s = noise.Run(noise_rounds, &weighted, &r); !s.ok()) return s;
  }
  if (estimate_noise) noise.Report(&r);
  memory.End(kRefinePhases[2]);
  // The information at the solution: the noise estimate's last, or computed
  // here when the covariances or the noise check need it anyway, so that it
  // can also tell whether the polish has anything left to do.
  const bool check_noise = options.noise_check || estimate_noise;
  std::unique_ptr<internal::InformationAtSolution> last = noise.TakeInformation();
  if (!last && (options.covariance || check_noise) && r.solve.converged) {
    StatusOr<std::unique_ptr<internal::InformationAtSolution>> info =
        internal::InformationAtSolution::Compute(r.problem.get(), options.smoother.num_threads);
    if (info.ok()) last = std::move(info).value();  // else AtSolution reports why
  }
  Polish(options, &last, &r);
  memory.End(kRefinePhases[3]);
  r.warnings = r.solve.warnings;
  if ((options.covariance || check_noise) && r.solve.converged) {
    AtSolution(options, std::move(last), check_noise, &r);
  }
  memory.End(kRefinePhases[4]);
  r.peak_memory_mb = memory.peaks_mb();
  if (r.noise) internal::ReportNoiseMismatch(*r.noise, options.noise_model, &r);

  const SmootherProblem& p = *r.problem;
  if (r.covariances) ReportBiasesHeldByPrior(p, *r.covariances, &r);
  for (std::string& w : PixelTrackWarnings(p)) r.warnings.push_back(std::move(w));
  r.frame_pose_noise = FramePoseNoiseOf(p);
  if (std::optional<std::string> w = FramePoseNoiseWarning(r.frame_pose_noise, p.options().keyframe_interval_s)) {
    r.warnings.push_back(std::move(*w));
  }
  if (p.dropped_observations() > 0) {
    char text[200];
    std::snprintf(text, sizeof(text),
                  "%d observations and position fixes outside the IMU log (%.3f-%.3f s) were left out, from %.3f "
                  "to %.3f s",
                  p.dropped_observations(), ToSeconds(dataset.imu.front().t_ns), ToSeconds(dataset.imu.back().t_ns),
                  ToSeconds(p.dropped_from()), ToSeconds(p.dropped_to()));
    r.warnings.push_back(text);
  }
  r.wall_time_s = Since(start);
  return r;
}

TrajectoryEstimate RefineResult::Estimate() const {
  TrajectoryEstimate e;
  const SmootherProblem& p = *problem;
  for (int k = 0; k < p.num_keyframes(); ++k) {
    e.t_ns.push_back(p.keyframe_time(k));
    e.states.push_back(p.State(k));
  }
  for (int l = 0; l < p.num_landmarks(); ++l) e.landmarks.push_back({p.landmark_id(l), p.Landmark(l), p.landmark_known(l)});
  if (p.bias_mode() != BiasMode::kNone) {
    for (int k = 0; k < p.num_keyframes(); ++k) e.biases.push_back(p.Biases(k));
  }
  if (covariances) {
    e.covariances = covariances->states;
    e.landmark_covariances = covariances->landmarks;
    if (p.bias_mode() != BiasMode::kNone) {
      const bool per_keyframe = p.bias_mode() == BiasMode::kRandomWalk;
      for (int k = 0; k < p.num_keyframes(); ++k) {
        e.bias_covariances.push_back(covariances->biases[per_keyframe ? static_cast<std::size_t>(k) : 0]);
      }
    }
  }
  return e;
}

}  // namespace obslam
