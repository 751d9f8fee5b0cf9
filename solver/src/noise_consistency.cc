#include "obslam/solver/noise_consistency.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <ceres/crs_matrix.h>
#include <Eigen/Core>

#include "obslam/core/enum_names.h"
#include "information_at_solution.h"
#include "normal_matrix.h"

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
    case FactorKind::kPropagatedObservation:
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

// The landmark slot a camera factor observes (its landmark block: the
// second of a keyframe's pixel, the third of a frame's).
int ObservedLandmark(const SmootherProblem& p, const internal::SolveForm& form, ceres::ResidualBlockId id) {
  std::vector<double*> blocks;
  form.problem.GetParameterBlocksForResidualBlock(id, &blocks);
  for (const double* b : blocks) {
    if (const int l = p.LandmarkOf(b); l >= 0) return l;
  }
  return -1;
}

}  // namespace

namespace internal {

NoiseConsistency FitNoise(const SmootherProblem& p, const InformationAtSolution& info, const std::set<int>& excluded) {
  const SolveForm& form = info.form();
  std::vector<NoiseGroupFit> fits;
  for (NoiseGroup g : kAllNoiseGroups) fits.push_back({g});
  std::vector<bool> present(fits.size(), false);
  std::vector<RowRanges> rows_of(fits.size());  // each group's rows of J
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
          const double r_i = info.residuals()[static_cast<std::size_t>(i)];
          fit.chi_square += r_i * r_i;
        }
        fit.redundancy += m;
        RowRanges& rows = rows_of[g];
        if (!rows.empty() && rows.back().second == row) {
          rows.back().second = row + m;
        } else {
          rows.emplace_back(row, row + m);
        }
      }
      row += m;
    }
  }
  // The leverages of a group's residuals add up to tr(A^{-1} A_g), A_g the
  // Gram matrix of its rows.
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(info.J().num_cols);
  for (std::size_t g = 0; g < fits.size(); ++g) {
    if (present[g]) fits[g].redundancy -= info.S().TraceProduct(NormalMatrix(info.J(), ones, rows_of[g]));
  }
  NoiseConsistency out;
  for (std::size_t g = 0; g < fits.size(); ++g) {
    if (present[g]) out.groups.push_back(fits[g]);
  }
  out.shift = info.shift();
  return out;
}

}  // namespace internal

StatusOr<NoiseConsistency> ComputeNoiseConsistency(SmootherProblem* p, int num_threads, const std::set<int>& excluded) {
  const auto start = std::chrono::steady_clock::now();
  StatusOr<std::unique_ptr<internal::InformationAtSolution>> info =
      internal::InformationAtSolution::Compute(p, num_threads);
  if (!info.ok()) return Status::Error("noise consistency: " + info.status().message());
  NoiseConsistency out = internal::FitNoise(*p, *info.value(), excluded);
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
