#include "solve_form.h"

#include <set>

#include "obslam/solver/gauge_transform.h"
#include "obslam/solver/nav_state_block.h"

namespace obslam::internal {

namespace {
ceres::Problem::Options Borrowing() {
  ceres::Problem::Options o;
  o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return o;
}
}  // namespace

SolveForm::SolveForm() : problem(Borrowing()) {}

namespace {
// Whether every block of a residual lies inside the window.
bool InWindow(const SmootherProblem& p, const std::vector<double*>& blocks, int keyframe_limit) {
  if (keyframe_limit < 0) return true;
  for (const double* b : blocks) {
    const int k = p.KeyframeOf(b);
    if (k >= keyframe_limit) return false;
    const int l = p.LandmarkOf(b);
    if (l >= 0 && p.first_keyframe(l) >= keyframe_limit) return false;
    const int bias = p.BiasOf(b);
    if (p.bias_mode() == BiasMode::kRandomWalk && bias >= keyframe_limit) return false;
  }
  return true;
}
}  // namespace

void BuildSolveForm(SmootherProblem* p, SolveForm* form, int keyframe_limit) {
  const ceres::Problem& posed = p->problem();
  const bool hold_gauge = p->gauge() == GaugeMode::kPrior ||
                          (p->gauge() == GaugeMode::kFree && !p->has_absolute_factors());
  form->with_gauge_block = p->gauge() == GaugeMode::kPrior;
  std::set<ceres::ResidualBlockId> seen_through_gauge;
  if (form->with_gauge_block) {
    const SmootherProblem::Factors& f = p->factors();
    seen_through_gauge.insert(f.state_prior.begin(), f.state_prior.end());
    seen_through_gauge.insert(f.known_landmark.begin(), f.known_landmark.end());
  }
  std::vector<ceres::ResidualBlockId> residuals;
  posed.GetResidualBlocks(&residuals);
  std::set<double*> added;
  double* first = p->state_block(0);
  const auto add_block = [&](double* b) {
    if (!added.insert(b).second) return;
    const ceres::Manifold* manifold = posed.GetManifold(b);
    if (b == first && hold_gauge) {
      form->held_first = std::make_unique<NavStateManifold>(
          std::array<bool, 9>{true, true, true, false, false, false, false, false, true});
      manifold = form->held_first.get();
    }
    form->problem.AddParameterBlock(b, posed.ParameterBlockSize(b), const_cast<ceres::Manifold*>(manifold));
    if (posed.IsParameterBlockConstant(b)) form->problem.SetParameterBlockConstant(b);
  };
  if (form->with_gauge_block) form->problem.AddParameterBlock(form->gauge, 4);
  for (ceres::ResidualBlockId id : residuals) {
    std::vector<double*> params;
    posed.GetParameterBlocksForResidualBlock(id, &params);
    if (!InWindow(*p, params, keyframe_limit)) continue;
    for (double* b : params) add_block(b);
    const ceres::CostFunction* cost = posed.GetCostFunctionForResidualBlock(id);
    ceres::LossFunction* loss = const_cast<ceres::LossFunction*>(posed.GetLossFunctionForResidualBlock(id));
    if (seen_through_gauge.count(id) != 0) {
      form->wrappers.push_back(std::make_unique<GaugeTransformedCost>(cost));
      cost = form->wrappers.back().get();
      params.push_back(form->gauge);
    }
    form->problem.AddResidualBlock(const_cast<ceres::CostFunction*>(cost), loss, params);
  }
}

void ApplyGauge(const double* g, SmootherProblem* p) {
  const GaugeTransform G = GaugeTransform::FromBlock(g);
  for (int k = 0; k < p->num_keyframes(); ++k) {
    const NavStateBlock moved = ToBlock(G.Apply(p->State(k)));
    std::copy(moved.begin(), moved.end(), p->state_block(k));
  }
  for (int l = 0; l < p->num_landmarks(); ++l) {
    if (p->landmark_known(l)) continue;
    Eigen::Map<Eigen::Vector3d> m(p->landmark_block(l));
    m = G.Apply(Eigen::Vector3d(m));
  }
}


}  // namespace obslam::internal
