#include "obslam/diagnostics/problem_jacobian.h"

#include <numeric>

#include <ceres/cost_function.h>
#include <ceres/problem.h>

#include "obslam/solver/nav_state_manifold.h"

namespace obslam {

std::string JacobianBlock::DirectionName(int i) const {
  static const char* const kState[9] = {"dp_x", "dp_y", "dp_z", "dv_x", "dv_y", "dv_z", "psi_x", "psi_y", "psi_z"};
  static const char* const kBias[6] = {"ba_x", "ba_y", "ba_z", "bg_x", "bg_y", "bg_z"};
  static const char* const kAxis[3] = {"x", "y", "z"};
  switch (kind) {
    case Kind::kState:
      return name + "." + kState[i];
    case Kind::kBias:
      return name + "." + kBias[i];
    case Kind::kLandmark:
      return name + "_" + kAxis[i];
  }
  return name;
}

void ProblemJacobian::AddUnobservedLandmark(int id) {
  JacobianBlock b;
  b.kind = JacobianBlock::Kind::kLandmark;
  b.index = static_cast<int>(landmarks.size());
  b.name = "m" + std::to_string(id);
  b.offset = columns;
  b.columns = {columns, columns + 1, columns + 2};
  landmarks.push_back(std::move(b));
  columns += 3;
  J.num_cols = columns;
}

std::string ProblemJacobian::ColumnName(int column) const {
  for (const std::vector<JacobianBlock>* list : {&states, &biases, &landmarks}) {
    for (const JacobianBlock& b : *list) {
      for (std::size_t i = 0; i < b.columns.size(); ++i) {
        if (b.columns[i] == column) return b.DirectionName(static_cast<int>(i));
      }
    }
  }
  return "column " + std::to_string(column);
}

ceres::CRSMatrix StackedJacobian(ceres::Problem* problem, const std::vector<double*>& blocks) {
  ceres::Problem::EvaluateOptions eval;
  eval.parameter_blocks = blocks;
  ceres::CRSMatrix J;
  problem->Evaluate(eval, nullptr, nullptr, nullptr, &J);
  return J;
}

ProblemJacobian ExtractJacobian(SmootherProblem* p, const FactorSelection& select, bool free_first_state) {
  // A problem borrowing the blocks, cost functions and manifolds of `p`, with
  // the chosen residuals only (and, on request, the whole first tangent).
  const ceres::Problem& posed = p->problem();
  ceres::Problem::Options borrowing;
  borrowing.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  borrowing.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  borrowing.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(borrowing);
  const NavStateManifold full;

  ProblemJacobian out;
  std::vector<double*> free_blocks;
  int column = 0;
  const auto add = [&](double* block, JacobianBlock::Kind kind, int index, const std::string& name, int size,
                       std::vector<JacobianBlock>* list) {
    JacobianBlock b;
    b.kind = kind;
    b.index = index;
    b.name = name;
    b.columns.assign(static_cast<std::size_t>(size), -1);
    const ceres::Manifold* manifold = posed.GetManifold(block);
    const bool held_dims = kind == JacobianBlock::Kind::kState && posed.ParameterBlockTangentSize(block) < 9;
    if (held_dims && free_first_state) manifold = &full;
    problem.AddParameterBlock(block, posed.ParameterBlockSize(block), const_cast<ceres::Manifold*>(manifold));
    if (posed.IsParameterBlockConstant(block)) {
      problem.SetParameterBlockConstant(block);
      out.held.push_back(name + " (held constant)");
    } else {
      free_blocks.push_back(block);
      b.offset = column;
      if (held_dims && !free_first_state) {
        out.held.push_back(name + " position and yaw (held by the gauge)");
        for (int i : dynamic_cast<const NavStateManifold*>(manifold)->free_directions()) {
          b.columns[static_cast<std::size_t>(i)] = column++;
        }
      } else {
        std::iota(b.columns.begin(), b.columns.end(), column);
        column += size;
      }
    }
    list->push_back(std::move(b));
  };
  for (int k = 0; k < p->num_keyframes(); ++k) {
    add(p->state_block(k), JacobianBlock::Kind::kState, k, "x" + std::to_string(k), 9, &out.states);
  }
  for (int b = 0; b < p->num_bias_blocks(); ++b) {
    add(p->bias_block(b), JacobianBlock::Kind::kBias, b,
        "b" + std::to_string(b), 6, &out.biases);
  }
  for (int l = 0; l < p->num_landmarks(); ++l) {
    add(p->landmark_block(l), JacobianBlock::Kind::kLandmark, l, "m" + std::to_string(p->landmark_id(l)), 3,
        &out.landmarks);
  }
  out.columns = column;
  for (FactorKind kind : kAllFactorKinds) {
    if (!select(kind)) continue;
    for (ceres::ResidualBlockId id : p->factors(kind)) {
      std::vector<double*> params;
      posed.GetParameterBlocksForResidualBlock(id, &params);
      problem.AddResidualBlock(const_cast<ceres::CostFunction*>(posed.GetCostFunctionForResidualBlock(id)),
                               const_cast<ceres::LossFunction*>(posed.GetLossFunctionForResidualBlock(id)), params);
    }
  }
  if (problem.NumResidualBlocks() > 0) {
    out.J = StackedJacobian(&problem, free_blocks);
  } else {
    out.J.num_rows = 0;
    out.J.rows = {0};
  }
  out.J.num_cols = column;
  return out;
}

}  // namespace obslam
