#include "noise_estimation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <memory>
#include <string>

#include "refine_rounds.h"

namespace obslam::internal {

namespace {

// "imu variance factor 33.6 (sigma now 5.8 x stated)", for progress; x: the
// searches' log variance scales after the step.
std::string RoundText(const NoiseConsistency& fit, const std::vector<double>& step, const std::vector<double>& x) {
  std::string text;
  for (std::size_t g = 0; g < step.size(); ++g) {
    if (step[g] == 1.0) continue;
    char item[112];
    std::snprintf(item, sizeof(item), "%s%s variance factor %.3g (sigma now %.3g x stated)", text.empty() ? "" : ", ",
                  ToString(kEstimatedGroups[g]).c_str(), fit.Find(kEstimatedGroups[g])->VarianceFactor(),
                  std::exp(0.5 * x[g]));
    text += item;
  }
  return text;
}

// Whether p has factors of `group`.
bool HasFactors(const SmootherProblem& p, NoiseGroup group) {
  for (FactorKind kind : kAllFactorKinds) {
    if (GroupOf(kind) == group && !p.factors(kind).empty()) return true;
  }
  return false;
}

}  // namespace

NoiseEstimation::NoiseEstimation() : search_(std::size(kEstimatedGroups)) {}

double NoiseEstimation::Search::Next(double g) const {
  if (last && g != last->second) {
    const double secant = -g * (x - last->first) / (g - last->second);
    if (secant * g > 0.0 && std::abs(secant) <= kMaxSecantGain * std::abs(g)) return x + secant;
  }
  return x + g;
}

std::vector<double> NoiseEstimation::Steps(const NoiseConsistency& fit) {
  std::vector<double> step(search_.size(), 1.0);
  for (std::size_t g = 0; g < step.size(); ++g) {
    const NoiseGroupFit* group = fit.Find(kEstimatedGroups[g]);
    if (group == nullptr || !(group->redundancy >= kNoiseMinRedundancy)) continue;
    const double factor = group->VarianceFactor();
    if (!(factor >= kNoiseFreeFactor)) continue;
    // A group not yet reweighted is reweighted only when its factor is
    // significantly off 1; one already reweighted, until the fixed point.
    Search& s = search_[g];
    const double significant = kNoiseSignificantSigmas * std::sqrt(2.0 / group->redundancy);
    const double tolerance = s.x == 0.0 ? std::max(kNoiseSettled, significant) : kNoiseSettled;
    if (std::abs(factor - 1.0) <= tolerance) continue;
    const double next = s.Next(std::log(factor));
    s.last = std::make_pair(s.x, std::log(factor));
    step[g] = std::exp(0.5 * (next - s.x));
    s.x = next;
  }
  return step;
}

Status NoiseEstimation::Run(const RefineOptions& options, Dataset* weighted, RefineResult* r, std::set<int>* rejected) {
  bool settled = false;
  for (int round = 0; round <= kNoiseRounds && r->solve.converged; ++round) {
    StatusOr<std::unique_ptr<InformationAtSolution>> info = SettledInformation(options, nullptr, r);
    if (!info.ok()) return Status::Error("noise estimate: " + info.status().message());
    if (!r->solve.converged) break;
    information_ = std::move(info).value();
    const TrackTest tracks = OutlierTracks(*r->problem);
    const NoiseConsistency fit = FitNoise(*r->problem, *information_, SlotsOf(*r->problem, tracks.outliers));
    const std::vector<Search> before = search_;
    const std::vector<double> step = Steps(fit);
    if (std::all_of(step.begin(), step.end(), [](double f) { return f == 1.0; })) {
      settled = true;
      break;
    }
    if (round == kNoiseRounds) {  // the fit after the last solve allowed
      search_ = before;
      break;
    }
    information_.reset();  // not at the next solution; its memory is the solve's
    Dataset next = *weighted;
    for (std::size_t g = 0; g < step.size(); ++g) ScaleNoise(kEstimatedGroups[g], step[g], &next);
    std::set<int> leave_out = rejected != nullptr ? *rejected : std::set<int>();
    if (rejected != nullptr && tracks.outliers.size() <= kMaxOutlierShare * tracks.tracks) {
      const NoiseGroupFit* camera = fit.Find(NoiseGroup::kCamera);
      const std::set<int> clear = tracks.Clear(camera != nullptr ? camera->VarianceFactor() : 1.0);
      leave_out.insert(clear.begin(), clear.end());
    }
    const auto build = [&](const std::set<int>& without) {
      return SmootherProblem::Build(without.empty() ? next : WithoutTracks(next, without), options.smoother,
                                    r->problem.get(), /*warm_landmarks=*/true);
    };
    StatusOr<std::unique_ptr<SmootherProblem>> again = build(leave_out);
    if (!again.ok() && rejected != nullptr && leave_out != *rejected) {
      // Some keyframe saw only the new clear outliers: they stay in this round.
      leave_out = *rejected;
      again = build(leave_out);
    }
    if (!again.ok()) {
      search_ = before;
      r->solve.warnings.push_back("the estimated noise could not be used (" + again.status().message() +
                                  "); the solution before is kept");
      return Status::Ok();
    }
    if (options.smoother.progress) {
      std::vector<double> x;
      for (const Search& s : search_) x.push_back(s.x);
      const std::size_t more = rejected != nullptr ? leave_out.size() - rejected->size() : 0;
      std::fprintf(stderr, "refine: noise round %d: %s; solving again%s\n", round + 1, RoundText(fit, step, x).c_str(),
                   more > 0 ? (" without " + std::to_string(more) + " more clear outlier tracks").c_str() : "");
    }
    ++r->noise_rounds;
    // The build from the solution triangulates every track from it, so a few
    // may join or leave (EuRoC V1_02 stereo: a handful of its 2,900). The
    // secant goes on across them: each round's fit decides at its own
    // problem, and restarting cost a round there (4 s).
    if (!SolveAgain(std::move(again).value(), options, "with the estimated noise", r)) {
      search_ = before;
      break;
    }
    *weighted = std::move(next);
    if (rejected != nullptr) *rejected = std::move(leave_out);
  }
  if (!settled && r->solve.converged) {
    r->solve.warnings.push_back("the noise estimate had not settled after " + std::to_string(kNoiseRounds) +
                                " rounds (a variance factor more than 5% off 1 at the solution; summary.json: "
                                "noise); the last weights are kept");
  }
  return Status::Ok();
}

void NoiseEstimation::Restart() {
  for (Search& s : search_) s.last.reset();
}

void NoiseEstimation::Report(RefineResult* r) const {
  for (std::size_t g = 0; g < search_.size(); ++g) {
    const double scale = std::exp(0.5 * search_[g].x);
    if (!HasFactors(*r->problem, kEstimatedGroups[g])) continue;
    r->noise_scales.push_back({kEstimatedGroups[g], scale});
    if (scale == 1.0) continue;
    char text[320];
    std::snprintf(text, sizeof(text),
                  "the %s noise of dataset.yaml does not explain its residuals: estimated %.3g times the stated "
                  "sigma, and the factors weighted by that (summary.json: noise; --noise_model stated keeps "
                  "dataset.yaml's)",
                  ToString(kEstimatedGroups[g]).c_str(), scale);
    r->solve.warnings.push_back(text);
  }
}

void ReportNoiseMismatch(const NoiseConsistency& fit, NoiseModel model, RefineResult* r) {
  for (const NoiseGroupFit& g : fit.groups) {
    const double factor = g.VarianceFactor();
    if (g.group == NoiseGroup::kPriors || !(g.redundancy >= kNoiseMinRedundancy)) continue;
    if (factor <= kNoiseMismatch && factor >= 1.0 / kNoiseMismatch) continue;
    char text[480];
    if (factor < kNoiseFreeFactor) {
      std::snprintf(text, sizeof(text),
                    "the %s residuals are essentially zero (variance factor %.2g of the stated noise): noise-free "
                    "data, for which the stated noise is kept as the weights",
                    ToString(g.group).c_str(), factor);
      r->warnings.push_back(text);
      continue;
    }
    const bool estimable = std::find(std::begin(kEstimatedGroups), std::end(kEstimatedGroups), g.group) !=
                           std::end(kEstimatedGroups);
    const bool estimated = estimable && model == NoiseModel::kEstimated;
    const char* hint = estimated   ? ""
                       : estimable ? "; --noise_model estimated reweights them"
                                   : "; refine does not estimate this noise: its value in the dataset sets it";
    std::snprintf(text, sizeof(text),
                  "the %s residuals are %.3g times the variance their %s noise explains (chi-square %.6g over "
                  "redundancy %.6g): the %s noise is %s by a factor %.2g in sigma, which weights these factors %s%s",
                  ToString(g.group).c_str(), factor, estimated ? "estimated" : "stated", g.chi_square, g.redundancy,
                  ToString(g.group).c_str(), factor > 1.0 ? "too small" : "too large", std::sqrt(factor),
                  factor > 1.0 ? "too much" : "too little", hint);
    r->warnings.push_back(text);
  }
}

}  // namespace obslam::internal
