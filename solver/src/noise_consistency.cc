#include "obslam/solver/noise_consistency.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <ceres/crs_matrix.h>
#include <Eigen/Core>

#include "obslam/core/enum_names.h"
#include "noise_fit.h"

namespace obslam {

namespace {
constexpr std::pair<NoiseGroup, const char*> kGroupNames[] = {{NoiseGroup::kImu, "imu"},
                                                              {NoiseGroup::kBiasRandomWalk, "bias_random_walk"},
                                                              {NoiseGroup::kCamera, "camera"},
                                                              {NoiseGroup::kPositionFix, "position_fixes"},
                                                              {NoiseGroup::kPriors, "priors"}};
}  // namespace

std::string ToString(NoiseGroup group) { return EnumName(group, kGroupNames); }
bool FromString(std::string_view text, NoiseGroup* group) { return LookupEnumName(text, kGroupNames, group); }

NoiseGroup GroupOf(FactorKind kind) {
  switch (kind) {
    case FactorKind::kImu:
      return NoiseGroup::kImu;
    case FactorKind::kBiasRandomWalk:
      return NoiseGroup::kBiasRandomWalk;
    case FactorKind::kLandmark:
    case FactorKind::kKnownLandmark:
      return NoiseGroup::kCamera;
    case FactorKind::kPositionFix:
      return NoiseGroup::kPositionFix;
    case FactorKind::kBiasPrior:
    case FactorKind::kStatePrior:
    case FactorKind::kLandmarkPrior:
      return NoiseGroup::kPriors;
  }
  return NoiseGroup::kPriors;
}

double NoiseGroupFit::VarianceFactor() const {
  return redundancy > 0.0 ? chi_square / redundancy : std::numeric_limits<double>::quiet_NaN();
}

const NoiseGroupFit* NoiseConsistency::Find(NoiseGroup group) const {
  for (const NoiseGroupFit& g : groups) {
    if (g.group == group) return &g;
  }
  return nullptr;
}

namespace {

// tr(J_b A^{-1} J_b^T) for the residual block in rows [begin, end) of J.
double Leverage(const ceres::CRSMatrix& J, int begin, int end, const internal::SelectedInverse& S) {
  std::vector<int> cols;
  for (int i = J.rows[begin]; i < J.rows[end]; ++i) cols.push_back(J.cols[i]);
  std::sort(cols.begin(), cols.end());
  cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
  Eigen::MatrixXd J_b = Eigen::MatrixXd::Zero(end - begin, static_cast<Eigen::Index>(cols.size()));
  for (int r = begin; r < end; ++r) {
    for (int i = J.rows[r]; i < J.rows[r + 1]; ++i) {
      const auto c = std::lower_bound(cols.begin(), cols.end(), J.cols[i]) - cols.begin();
      J_b(r - begin, c) = J.values[i];
    }
  }
  return (J_b * S.Block(cols, cols)).cwiseProduct(J_b).sum();
}

// The landmark slot a camera factor observes (its second block).
int ObservedLandmark(const SmootherProblem& p, const internal::SolveForm& form, ceres::ResidualBlockId id) {
  std::vector<double*> blocks;
  form.problem.GetParameterBlocksForResidualBlock(id, &blocks);
  return p.LandmarkOf(blocks[1]);
}

}  // namespace

namespace internal {

std::vector<ceres::ResidualBlockId> ResidualsByKind(const SolveForm& form) {
  std::vector<ceres::ResidualBlockId> ids;
  for (const auto& kind : form.factors) ids.insert(ids.end(), kind.begin(), kind.end());
  return ids;
}

NoiseConsistency FitNoise(const SmootherProblem& p, const SolveForm& form, const std::vector<double>& residuals,
                          const ceres::CRSMatrix& J, const SelectedInverse& S, const std::set<int>& excluded) {
  std::vector<NoiseGroupFit> fits;
  for (NoiseGroup g : kAllNoiseGroups) fits.push_back({g});
  std::vector<bool> present(fits.size(), false);
  int row = 0;
  for (FactorKind kind : kAllFactorKinds) {
    const auto g = static_cast<std::size_t>(GroupOf(kind));
    for (ceres::ResidualBlockId id : form.factors[static_cast<std::size_t>(kind)]) {
      const int m = form.problem.GetCostFunctionForResidualBlock(id)->num_residuals();
      const bool left_out =
          !excluded.empty() && GroupOf(kind) == NoiseGroup::kCamera && excluded.count(ObservedLandmark(p, form, id)) > 0;
      if (!left_out) {
        NoiseGroupFit& fit = fits[g];
        present[g] = true;
        fit.residuals += m;
        for (int i = row; i < row + m; ++i) {
          fit.chi_square += residuals[static_cast<std::size_t>(i)] * residuals[static_cast<std::size_t>(i)];
        }
        fit.redundancy += m - Leverage(J, row, row + m, S);
      }
      row += m;
    }
  }
  NoiseConsistency out;
  for (std::size_t g = 0; g < fits.size(); ++g) {
    if (present[g]) out.groups.push_back(fits[g]);
  }
  return out;
}

}  // namespace internal

StatusOr<NoiseConsistency> ComputeNoiseConsistency(SmootherProblem* p, int num_threads, const std::set<int>& excluded) {
  const auto start = std::chrono::steady_clock::now();
  internal::SolveForm form;
  internal::BuildSolveForm(p, &form);
  ceres::Problem::EvaluateOptions eval;
  eval.num_threads = num_threads;
  std::vector<double*> blocks;
  form.problem.GetParameterBlocks(&blocks);
  for (double* b : blocks) {
    if (!form.problem.IsParameterBlockConstant(b)) eval.parameter_blocks.push_back(b);
  }
  eval.residual_blocks = internal::ResidualsByKind(form);
  std::vector<double> residuals;
  ceres::CRSMatrix J;
  if (!form.problem.Evaluate(eval, nullptr, &residuals, nullptr, &J)) {
    return Status::Error("noise consistency: the problem could not be evaluated at the solution");
  }
  double shift = 0.0;
  StatusOr<std::unique_ptr<internal::SelectedInverse>> S = internal::SelectedInverse::ComputeWithSmallestShift(J, &shift);
  if (!S.ok()) return S.status();
  NoiseConsistency out = internal::FitNoise(*p, form, residuals, J, *S.value(), excluded);
  out.shift = shift;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

void ScaleNoise(NoiseGroup group, double sigma_factor, Dataset* dataset) {
  ImuSpec& imu = dataset->config.imu;
  CameraSpec& camera = dataset->config.camera;
  switch (group) {
    case NoiseGroup::kImu:
      imu.accel_noise *= sigma_factor;
      imu.gyro_noise *= sigma_factor;
      return;
    case NoiseGroup::kBiasRandomWalk:
      imu.accel_bias_random_walk *= sigma_factor;
      imu.gyro_bias_random_walk *= sigma_factor;
      return;
    case NoiseGroup::kCamera:
      camera.range_noise *= sigma_factor;
      camera.bearing_noise_rad *= sigma_factor;
      camera.elevation_noise_rad *= sigma_factor;
      camera.position_noise *= sigma_factor;
      camera.pixel_noise *= sigma_factor;
      return;
    case NoiseGroup::kPositionFix:
      for (PositionFix& fix : dataset->position_fixes) fix.sigma *= sigma_factor;
      return;
    case NoiseGroup::kPriors:
      return;
  }
}

}  // namespace obslam
