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

// tr(J_R A^{-1} J_R^T) for the rows R = [begin, end) of J: the sum of their
// leverages, from one block of A^{-1} over the columns they hold.
double Leverage(const ceres::CRSMatrix& J, int begin, int end, const internal::SelectedInverse& S) {
  std::vector<int> cols;
  for (int i = J.rows[begin]; i < J.rows[end]; ++i) cols.push_back(J.cols[i]);
  std::sort(cols.begin(), cols.end());
  cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
  Eigen::MatrixXd J_R = Eigen::MatrixXd::Zero(end - begin, static_cast<Eigen::Index>(cols.size()));
  for (int r = begin; r < end; ++r) {
    for (int i = J.rows[r]; i < J.rows[r + 1]; ++i) {
      const auto c = std::lower_bound(cols.begin(), cols.end(), J.cols[i]) - cols.begin();
      J_R(r - begin, c) = J.values[i];
    }
  }
  return (J_R * S.Block(cols)).cwiseProduct(J_R).sum();
}

// The leverages of a group's residual blocks, gathered while consecutive
// blocks hold the same columns as the first (a landmark's pixels seen from
// the frames after one keyframe, a stereo pair): one block of A^{-1} for them
// all.
class LeverageSum {
 public:
  LeverageSum(const ceres::CRSMatrix& J, const internal::SelectedInverse& S) : J_(J), S_(S) {}
  // Adds the residual block in rows [begin, end) to the group `g`.
  void Add(std::size_t g, int begin, int end) {
    if (begin_ < end_ && (g != g_ || begin != end_ || !internal::SameColumns(J_, begin_, begin))) Flush();
    if (begin_ == end_) {
      g_ = g;
      begin_ = begin;
    }
    end_ = end;
  }
  // The sums so far, group by group.
  const std::vector<double>& Sums() {
    Flush();
    return sums_;
  }

 private:
  void Flush() {
    if (begin_ == end_) return;
    if (sums_.size() <= g_) sums_.resize(g_ + 1, 0.0);
    sums_[g_] += Leverage(J_, begin_, end_, S_);
    begin_ = end_;
  }

  const ceres::CRSMatrix& J_;
  const internal::SelectedInverse& S_;
  std::size_t g_ = 0;
  int begin_ = 0, end_ = 0;
  std::vector<double> sums_;
};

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
  LeverageSum leverage(info.J(), info.S());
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
        leverage.Add(g, row, row + m);
      }
      row += m;
    }
  }
  const std::vector<double>& leverages = leverage.Sums();
  for (std::size_t g = 0; g < leverages.size(); ++g) fits[g].redundancy -= leverages[g];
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
