#include "solve_form.h"

#include <algorithm>
#include <array>
#include <functional>
#include <set>

#include <ceres/crs_matrix.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "obslam/solver/gauge_block.h"
#include "obslam/solver/gauge_transformed_cost.h"
#include "obslam/solver/gravity_dependent_factor.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/propagated_inverse_depth_factor.h"
#include "obslam/solver/propagated_reprojection_factor.h"
#include "obslam/solver/reprojection_factor.h"
#include "obslam/solver/tilted_gravity_cost.h"

namespace obslam::internal {

namespace {

ceres::Problem::Options Borrowing() {
  ceres::Problem::Options o;
  o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return o;
}

// g = g_0 + V delta: the gauge block moving only in span(V) (n x r, orthonormal).
class GaugeSubspaceManifold final : public ceres::Manifold {
 public:
  explicit GaugeSubspaceManifold(Eigen::MatrixXd V) : V_(std::move(V)) {}
  int AmbientSize() const override { return static_cast<int>(V_.rows()); }
  int TangentSize() const override { return static_cast<int>(V_.cols()); }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    Eigen::Map<Eigen::VectorXd> out(x_plus_delta, V_.rows());
    out = Eigen::Map<const Eigen::VectorXd>(x, V_.rows()) + V_ * Eigen::Map<const Eigen::VectorXd>(delta, V_.cols());
    return true;
  }
  bool PlusJacobian(const double*, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(jacobian, V_.rows(), V_.cols()) = V_;
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    Eigen::Map<Eigen::VectorXd> out(y_minus_x, V_.cols());
    out = V_.transpose() * (Eigen::Map<const Eigen::VectorXd>(y, V_.rows()) - Eigen::Map<const Eigen::VectorXd>(x, V_.rows()));
    return true;
  }
  bool MinusJacobian(const double*, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(jacobian, V_.cols(), V_.rows()) =
        V_.transpose();
    return true;
  }

 private:
  Eigen::MatrixXd V_;
};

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

// Splits the directions of (t, theta) into those the absolute residuals see
// (returned, 4 x s) and those they do not (4 x (4 - s)), at the current values.
Eigen::MatrixXd SeenGauge(const std::vector<ceres::ResidualBlockId>& absolute, SolveForm* form,
                          Eigen::MatrixXd* unseen_basis) {
  *unseen_basis = Eigen::Matrix4d::Identity();
  if (absolute.empty()) return Eigen::MatrixXd(4, 0);  // (an empty list would mean all of them)
  ceres::Problem::EvaluateOptions eval;
  eval.residual_blocks = absolute;
  eval.parameter_blocks = {form->gauge};
  ceres::CRSMatrix crs;
  form->problem.Evaluate(eval, nullptr, nullptr, nullptr, &crs);
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  for (int r = 0; r < crs.num_rows; ++r) {
    Eigen::Vector4d row = Eigen::Vector4d::Zero();
    for (int i = crs.rows[static_cast<std::size_t>(r)]; i < crs.rows[static_cast<std::size_t>(r) + 1]; ++i) {
      const int col = crs.cols[static_cast<std::size_t>(i)];
      if (col < 4) row[col] = crs.values[static_cast<std::size_t>(i)];
    }
    A += row * row.transpose();
  }
  // Column-scaled (metres against radians), then split by eigenvalue.
  const Eigen::Vector4d d = A.diagonal().cwiseSqrt();
  const Eigen::Vector4d inv_d = (d.array() > 0.0).select(d.cwiseInverse(), 0.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(inv_d.asDiagonal() * A * inv_d.asDiagonal());
  const double largest = eig.eigenvalues().maxCoeff();
  Eigen::MatrixXd unseen_scaled(4, 0);
  for (int i = 0; i < 4; ++i) {
    if (!(eig.eigenvalues()[i] > kUnseenGauge * largest)) {
      unseen_scaled.conservativeResize(4, unseen_scaled.cols() + 1);
      unseen_scaled.rightCols(1) = eig.eigenvectors().col(i);
    }
  }
  // Null vectors of A: D^{-1} times those of the scaled matrix (an unseen
  // axis, d_i = 0, is its own null vector).
  Eigen::MatrixXd unseen = inv_d.asDiagonal() * unseen_scaled;
  for (int i = 0; i < 4; ++i) {
    if (d[i] == 0.0) {
      unseen.conservativeResize(4, unseen.cols() + 1);
      unseen.rightCols(1) = Eigen::Vector4d::Unit(i);
    }
  }
  Eigen::MatrixXd basis(4, 0);
  Eigen::MatrixXd seen = Eigen::Matrix4d::Identity();
  if (unseen.cols() > 0) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(unseen, Eigen::ComputeFullU);
    int r = 0;
    while (r < svd.singularValues().size() && svd.singularValues()[r] > 1e-12 * svd.singularValues()[0]) ++r;
    basis = svd.matrixU().leftCols(r);
    seen = svd.matrixU().rightCols(4 - r);
  }
  *unseen_basis = basis;
  return seen;
}

// [A 0; 0 I]: a basis of (t, theta) directions padded to the gauge block,
// with the tilt's own directions appended when `with_tilt`.
Eigen::MatrixXd InGaugeBlock(const Eigen::MatrixXd& A, int gauge_size, bool with_tilt) {
  const int tilt = gauge_size - kYawTranslationBlockSize;
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(gauge_size, A.cols() + (with_tilt ? tilt : 0));
  out.topLeftCorner(kYawTranslationBlockSize, A.cols()) = A;
  if (with_tilt) out.bottomRightCorner(tilt, tilt).setIdentity();
  return out;
}

// The anchors of the landmarks only pixel tracks see (the earliest keyframe
// in the window that sees each, and its camera), with lambda from the
// current xyz; form->inverse_depth gets one entry per landmark slot.
void ChooseAnchors(SmootherProblem* problem, int keyframe_limit, SolveForm* form) {
  SmootherProblem& p = *problem;
  const ceres::Problem& posed = p.problem();
  form->inverse_depth.assign(static_cast<std::size_t>(p.num_landmarks()), InverseDepthLandmark{});
  std::vector<bool> excluded(static_cast<std::size_t>(p.num_landmarks()), false);
  for (FactorKind kind : kAllFactorKinds) {
    for (ceres::ResidualBlockId id : p.factors(kind)) {
      std::vector<double*> params;
      posed.GetParameterBlocksForResidualBlock(id, &params);
      const ceres::CostFunction* cost = posed.GetCostFunctionForResidualBlock(id);
      const auto* pixel = dynamic_cast<const ReprojectionFactor*>(cost);
      // A frame's pixel between keyframes has its inverse-depth form too, but
      // no keyframe camera to anchor in.
      const bool propagated = kind == FactorKind::kPropagatedObservation &&
                              dynamic_cast<const PropagatedReprojectionFactor*>(cost) != nullptr;
      const bool anchorable = (kind == FactorKind::kLandmark && pixel != nullptr && params.size() == 2) || propagated;
      for (const double* b : params) {
        const int l = p.LandmarkOf(b);
        if (l < 0) continue;
        InverseDepthLandmark& entry = form->inverse_depth[static_cast<std::size_t>(l)];
        if (!anchorable || p.landmark_known(l)) {
          excluded[static_cast<std::size_t>(l)] = true;
          continue;
        }
        if (propagated || !InWindow(p, params, keyframe_limit)) continue;
        const int k = p.KeyframeOf(params[0]);
        if (entry.anchor < 0 || k < entry.anchor) {
          entry.anchor = k;
          entry.camera = &pixel->camera();
        }
      }
    }
  }
  for (int l = 0; l < p.num_landmarks(); ++l) {
    InverseDepthLandmark& entry = form->inverse_depth[static_cast<std::size_t>(l)];
    if (entry.anchor < 0) continue;
    const Eigen::Map<const Eigen::Vector3d> m(p.landmark_block(l));
    if (excluded[static_cast<std::size_t>(l)] ||
        !ToInverseDepth(p.State(entry.anchor), *entry.camera, m, entry.lambda.data()) ||
        entry.lambda[2] < kMinInverseDepth) {
      entry = InverseDepthLandmark{};
    }
  }
}

// The inverse-depth factor replacing the xyz reprojection factor `cost` of
// landmark slot l (blocks `params`: x_k, m or x_k, b_k, m), its parameter
// blocks and their roles under the gauge.
std::unique_ptr<ceres::CostFunction> InverseDepthCost(SmootherProblem* p, const ceres::CostFunction& cost,
                                                      SolveForm* form, int l, std::vector<double*>* params,
                                                      std::vector<BlockRole>* roles) {
  using R = BlockRole;
  InverseDepthLandmark& entry = form->inverse_depth[static_cast<std::size_t>(l)];
  double* x_k = (*params)[0];
  double* lambda = entry.lambda.data();
  const bool at_anchor = p->KeyframeOf(x_k) == entry.anchor;
  if (const auto* pixel = dynamic_cast<const ReprojectionFactor*>(&cost)) {
    if (at_anchor) {
      *params = {lambda};
      *roles = {R::kAnchoredLandmark};
      return std::make_unique<InverseDepthSameKeyframeFactor>(*entry.camera, pixel->camera(), pixel->uv_measured(),
                                                              pixel->pixel_sigma());
    }
    *params = {p->state_block(entry.anchor), x_k, lambda};
    *roles = {R::kNavState, R::kNavState, R::kAnchoredLandmark};
    return std::make_unique<InverseDepthFactor>(*entry.camera, pixel->camera(), pixel->uv_measured(),
                                                pixel->pixel_sigma());
  }
  const auto& frame = dynamic_cast<const PropagatedReprojectionFactor&>(cost);
  double* b_k = (*params)[1];
  const PropagatedPixel pixel{entry.camera, &frame.camera(), frame.uv_measured(), frame.pixel_sigma(), frame.delta(),
                              frame.g_n()};
  if (at_anchor) {
    *params = {x_k, b_k, lambda};
    *roles = {R::kNavState, R::kBias, R::kAnchoredLandmark};
    return std::make_unique<PropagatedInverseDepthAnchorFactor>(pixel);
  }
  *params = {p->state_block(entry.anchor), x_k, b_k, lambda};
  *roles = {R::kNavState, R::kNavState, R::kBias, R::kAnchoredLandmark};
  return std::make_unique<PropagatedInverseDepthFactor>(pixel);
}

}  // namespace

SolveForm::SolveForm() : problem(Borrowing()) {}

// The lambda arrays are inverse_depth's elements' members: a block is one
// when it lies in that storage.
bool SolveForm::IsInverseDepth(const double* block) const {
  if (inverse_depth.empty()) return false;
  const auto* first = reinterpret_cast<const char*>(inverse_depth.data());
  const auto* last = reinterpret_cast<const char*>(inverse_depth.data() + inverse_depth.size());
  const auto* b = reinterpret_cast<const char*>(block);
  const std::less<const char*> before;  // a total order, also for pointers into other objects
  return !before(b, first) && before(b, last);
}

void BuildSolveForm(SmootherProblem* p, SolveForm* form, int keyframe_limit, PixelLandmarks landmarks) {
  const ceres::Problem& posed = p->problem();
  if (landmarks == PixelLandmarks::kInverseDepth) ChooseAnchors(p, keyframe_limit, form);
  const bool hold_first = p->gauge() != GaugeMode::kFixed;
  const bool with_tilt = hold_first && p->bias_mode() != BiasMode::kNone;
  form->gauge_spec = {with_tilt ? kTiltedGaugeBlockSize : kYawTranslationBlockSize, p->State(0).p_n};
  form->bias_shift = {p->State(0).C_nb, GravityNav(p->gravity())};
  std::set<double*> added;
  double* first = p->state_block(0);
  const auto add_block = [&](double* b) {
    if (!added.insert(b).second) return;
    const ceres::Manifold* manifold = posed.GetManifold(b);
    if (b == first && hold_first) {
      std::array<bool, 9> held = kGaugeHeldDirections;
      if (with_tilt) held[6] = held[7] = true;  // psi_x, psi_y: the tilt is g's
      form->held_first = std::make_unique<NavStateManifold>(held);
      manifold = form->held_first.get();
    }
    form->problem.AddParameterBlock(b, posed.ParameterBlockSize(b), const_cast<ceres::Manifold*>(manifold));
    if (posed.IsParameterBlockConstant(b)) form->problem.SetParameterBlockConstant(b);
  };
  std::vector<ceres::ResidualBlockId> absolute;
  for (FactorKind kind : kAllFactorKinds) {
    const bool through_gauge =
        hold_first && (IsAbsolute(kind) || (with_tilt && (kind == FactorKind::kImu ||
                                                          kind == FactorKind::kPropagatedObservation ||
                                                          kind == FactorKind::kBiasPrior)));
    for (ceres::ResidualBlockId id : p->factors(kind)) {
      std::vector<double*> params;
      posed.GetParameterBlocksForResidualBlock(id, &params);
      if (!InWindow(*p, params, keyframe_limit)) continue;
      const ceres::CostFunction* cost = posed.GetCostFunctionForResidualBlock(id);
      std::vector<BlockRole> roles = BlockRoles(kind);
      const bool pixel = dynamic_cast<const ReprojectionFactor*>(cost) != nullptr ||
                         dynamic_cast<const PropagatedReprojectionFactor*>(cost) != nullptr;
      const int l = pixel ? p->LandmarkOf(params.back()) : -1;
      if (l >= 0 && !form->inverse_depth.empty() && form->inverse_depth[static_cast<std::size_t>(l)].anchor >= 0) {
        form->wrappers.push_back(InverseDepthCost(p, *cost, form, l, &params, &roles));
        cost = form->wrappers.back().get();
        double* lambda = form->inverse_depth[static_cast<std::size_t>(l)].lambda.data();
        if (!form->problem.HasParameterBlock(lambda)) form->problem.AddParameterBlock(lambda, kInverseDepthSize);
      }
      for (double* b : params) {
        if (!form->IsInverseDepth(b)) add_block(b);
      }
      ceres::LossFunction* loss = const_cast<ceres::LossFunction*>(posed.GetLossFunctionForResidualBlock(id));
      if (through_gauge) {
        if (!form->with_gauge_block) {
          form->problem.AddParameterBlock(form->gauge, form->gauge_spec.size);
          form->with_gauge_block = true;
        }
        if (with_tilt && !IsAbsolute(kind) && dynamic_cast<const GravityDependentFactor*>(cost) != nullptr) {
          form->wrappers.push_back(std::make_unique<TiltedGravityCost>(cost, roles, &form->bias_shift));
        } else {
          form->wrappers.push_back(std::make_unique<GaugeTransformedCost>(cost, roles, form->gauge_spec,
                                                                          with_tilt ? &form->bias_shift : nullptr));
        }
        cost = form->wrappers.back().get();
        params.push_back(form->gauge);
      }
      const ceres::ResidualBlockId added_id =
          form->problem.AddResidualBlock(const_cast<ceres::CostFunction*>(cost), loss, params);
      form->factors[static_cast<std::size_t>(kind)].push_back(added_id);
      if (through_gauge && IsAbsolute(kind)) absolute.push_back(added_id);
    }
  }
  if (!hold_first) return;
  if (!form->with_gauge_block) {
    form->unfixed_gauge = Eigen::Matrix4d::Identity();
    return;
  }
  Eigen::MatrixXd unseen;
  const Eigen::MatrixXd seen = SeenGauge(absolute, form, &unseen);
  form->unfixed_gauge = InGaugeBlock(unseen, form->gauge_spec.size, false);
  const Eigen::MatrixXd free = InGaugeBlock(seen, form->gauge_spec.size, with_tilt);
  if (free.cols() == 0) {
    form->problem.SetParameterBlockConstant(form->gauge);
  } else if (free.cols() < form->gauge_spec.size) {
    form->gauge_manifold = std::make_unique<GaugeSubspaceManifold>(free);
    form->problem.SetManifold(form->gauge, form->gauge_manifold.get());
  }
}

void ApplyGauge(SolveForm* form, SmootherProblem* p) {
  for (std::size_t l = 0; l < form->inverse_depth.size(); ++l) {
    const InverseDepthLandmark& entry = form->inverse_depth[l];
    if (entry.anchor < 0 || !form->problem.HasParameterBlock(entry.lambda.data())) continue;
    const double lambda[3] = {entry.lambda[0], entry.lambda[1], std::max(entry.lambda[2], kMinInverseDepth)};
    const Eigen::Vector3d m = FromInverseDepth(p->State(entry.anchor), *entry.camera, lambda);
    std::copy(m.data(), m.data() + 3, p->landmark_block(static_cast<int>(l)));
  }
  // g = 0 is the identity; applying it would still round the states.
  if (!form->with_gauge_block ||
      std::all_of(form->gauge, form->gauge + form->gauge_spec.size, [](double g) { return g == 0.0; })) {
    return;
  }
  const WorldMotion G = GaugeBlockMotion(form->gauge, form->gauge_spec);
  for (int k = 0; k < p->num_keyframes(); ++k) {
    const NavStateBlock moved = ToBlock(G.Apply(p->State(k)));
    std::copy(moved.begin(), moved.end(), p->state_block(k));
  }
  for (int l = 0; l < p->num_landmarks(); ++l) {
    if (p->landmark_known(l)) continue;
    Eigen::Map<Eigen::Vector3d> m(p->landmark_block(l));
    m = G.Apply(Eigen::Vector3d(m));
  }
  if (form->gauge_spec.size == kTiltedGaugeBlockSize) {
    const Eigen::Vector3d s = form->bias_shift.Shift(form->gauge);
    for (int b = 0; b < p->num_bias_blocks(); ++b) {
      Eigen::Map<Eigen::Vector3d>(p->bias_block(b)) += s;
    }
  }
  std::fill(form->gauge, form->gauge + form->gauge_spec.size, 0.0);
}

}  // namespace obslam::internal
