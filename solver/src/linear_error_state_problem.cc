#include "obslam/solver/linear_error_state_problem.h"

#include <cmath>

#include <ceres/cost_function.h>
#include <Eigen/Core>
#include <glog/logging.h>

namespace obslam {

namespace {

// r = sum_i A_i x_i.
class LinearFactor final : public ceres::CostFunction {
 public:
  explicit LinearFactor(std::vector<Eigen::MatrixXd> A) : A_(std::move(A)) {
    set_num_residuals(static_cast<int>(A_.front().rows()));
    for (const Eigen::MatrixXd& a : A_) mutable_parameter_block_sizes()->push_back(static_cast<int>(a.cols()));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    Eigen::Map<Eigen::VectorXd> r(residuals, num_residuals());
    r.setZero();
    for (std::size_t i = 0; i < A_.size(); ++i) {
      const Eigen::Index n = A_[i].cols();
      r += A_[i] * Eigen::Map<const Eigen::VectorXd>(parameters[i], n);
      if (jacobians != nullptr && jacobians[i] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(jacobians[i], A_[i].rows(),
                                                                                        n) = A_[i];
      }
    }
    return true;
  }

 private:
  std::vector<Eigen::MatrixXd> A_;
};

}  // namespace

std::unique_ptr<LinearErrorStateProblem> LinearErrorStateProblem::Build(const PwcsModel& model, double period_s,
                                                                         AttitudeSign sign) {
  CHECK_GT(period_s, 0.0);
  std::unique_ptr<LinearErrorStateProblem> p(new LinearErrorStateProblem());
  struct Epoch {
    int segment;
    Matrix9d transition;  // to the next epoch
    bool observes;        // first, middle or last epoch of its segment
  };
  std::vector<Epoch> epochs;
  for (std::size_t j = 0; j < model.segments.size(); ++j) {
    const PwcsSegment& seg = model.segments[j];
    const int n = std::max(3, static_cast<int>(std::ceil(seg.duration_s / period_s - 1e-9)));
    const Matrix9d Phi = ErrorTransition(seg.f_n, seg.duration_s / n, TransitionOrder::kExact);
    for (int i = 0; i < n; ++i) epochs.push_back({static_cast<int>(j), Phi, i == 0 || i == n / 2 || i == n - 1});
  }
  p->states_ = BlockArray<std::array<double, 9>>(epochs.size() + 1, {});
  p->landmarks_ = BlockArray<std::array<double, 3>>(model.landmarks_n.size(), {});
  p->problem_ = std::make_unique<ceres::Problem>();
  ceres::Problem& problem = *p->problem_;
  for (auto& x : p->states_) problem.AddParameterBlock(x.data(), 9);
  for (auto& m : p->landmarks_) problem.AddParameterBlock(m.data(), 3);

  const Eigen::MatrixXd I9 = Eigen::MatrixXd::Identity(9, 9);
  const Eigen::MatrixXd I3 = Eigen::MatrixXd::Identity(3, 3);
  for (std::size_t i = 0; i < epochs.size(); ++i) {
    problem.AddResidualBlock(new LinearFactor({-Eigen::MatrixXd(epochs[i].transition), I9}), nullptr,
                             p->states_[i].data(), p->states_[i + 1].data());
    if (!epochs[i].observes) continue;
    const PwcsSegment& seg = model.segments[static_cast<std::size_t>(epochs[i].segment)];
    for (int c : seg.seen) {
      const Eigen::Vector3d r = model.landmarks_n[static_cast<std::size_t>(c)] - seg.p_start_n;
      problem.AddResidualBlock(new LinearFactor({Eigen::MatrixXd(RelativePositionJacobianVehicle(r, sign)), I3}),
                               nullptr, p->states_[i].data(), p->landmarks_[static_cast<std::size_t>(c)].data());
    }
  }
  return p;
}

std::vector<double*> LinearErrorStateProblem::parameter_blocks() {
  std::vector<double*> blocks;
  for (auto& x : states_) blocks.push_back(x.data());
  for (auto& m : landmarks_) blocks.push_back(m.data());
  return blocks;
}

}  // namespace obslam
