#include "obslam/diagnostics/problem_gauges.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <set>

#include <ceres/manifold.h>
#include <Eigen/SVD>

#include "gauge_coordinates.h"
#include "obslam/diagnostics/subspace.h"
#include "world_motions.h"

namespace obslam {

namespace {

using internal::Multiply;
using internal::RoleSize;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
// |J_group g| above this times |J_group|_F |g| is information about g.
constexpr double kSees = 1e-9;
// A manifold reproduces an ambient derivative d when |PlusJacobian g - d|
// is at most this times |d|.
constexpr double kReproduced = 1e-8;
// A remainder direction of the null space carries at least this much of
// itself outside the free candidates' span.
constexpr double kOutside = 0.5;

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// One parameter block of the problem and its columns.
struct Block {
  double* values = nullptr;
  std::string name;
  int size = 0;
  int tangent = 0;
  bool constant = false;
  const ceres::Manifold* manifold = nullptr;
  int offset_ambient = 0;  // first ambient coordinate over all blocks
  int offset_var = -1;      // first variable tangent column; -1 when constant
};

Status CheckSpec(const ceres::Problem& problem, const ProblemGaugeSpec& spec) {
  std::set<const double*> tagged;
  for (const ProblemGaugeSpec::Tagged& t : spec.tagged()) {
    if (t.values == nullptr || !problem.HasParameterBlock(t.values)) {
      return Status::Error("gauge spec: block '" + t.name + "' is not a parameter block of the problem");
    }
    if (!tagged.insert(t.values).second) {
      return Status::Error("gauge spec: block '" + t.name + "' has two roles");
    }
    const int size = problem.ParameterBlockSize(t.values);
    if (size != RoleSize(t)) {
      return Status::Error("gauge spec: block '" + t.name + "' has " + std::to_string(size) +
                           " parameters, its role needs " + std::to_string(RoleSize(t)));
    }
  }
  for (const auto& [block, name] : spec.names()) {
    if (!problem.HasParameterBlock(const_cast<double*>(block))) {
      return Status::Error("gauge spec: named block '" + name + "' is not a parameter block of the problem");
    }
  }
  return Status::Ok();
}

// The problem's blocks: the tagged ones in the spec's order, then the others
// in Ceres' order (by address), so that columns of tagged blocks do not move
// between runs.
std::vector<Block> Blocks(const ceres::Problem& problem, const ProblemGaugeSpec& spec) {
  std::map<const double*, std::string> names = spec.names();
  std::vector<double*> values;
  std::set<const double*> seen;
  for (const ProblemGaugeSpec::Tagged& t : spec.tagged()) {
    names.emplace(t.values, t.name);
    if (seen.insert(t.values).second) values.push_back(t.values);
  }
  std::vector<double*> rest;
  problem.GetParameterBlocks(&rest);
  for (double* v : rest) {
    if (seen.insert(v).second) values.push_back(v);
  }
  std::vector<Block> blocks;
  int ambient = 0, var = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    Block b;
    b.values = values[i];
    const auto name = names.find(values[i]);
    b.name = name != names.end() ? name->second : "block_" + std::to_string(i);
    b.size = problem.ParameterBlockSize(values[i]);
    b.tangent = problem.ParameterBlockTangentSize(values[i]);
    b.constant = problem.IsParameterBlockConstant(values[i]);
    b.manifold = problem.GetManifold(values[i]);
    b.offset_ambient = ambient;
    ambient += b.size;
    if (!b.constant) {
      b.offset_var = var;
      var += b.tangent;
    }
    blocks.push_back(std::move(b));
  }
  return blocks;
}

// The Jacobian of each residual group over every block, constant ones too: in
// tangent coordinates, or in the blocks' own (ambient) coordinates.
struct GroupJacobian {
  std::string name;
  ceres::CRSMatrix J;
  double frobenius = 0.0;
};

StatusOr<std::vector<GroupJacobian>> GroupJacobians(ceres::Problem* posed, const ProblemGaugeSpec& spec,
                                                    const std::vector<Block>& blocks, bool ambient) {
  std::vector<ceres::ResidualBlockId> all;
  posed->GetResidualBlocks(&all);
  const std::set<ceres::ResidualBlockId> in_problem(all.begin(), all.end());
  std::vector<ProblemGaugeSpec::Group> groups = spec.groups();
  std::set<ceres::ResidualBlockId> grouped;
  for (const ProblemGaugeSpec::Group& g : groups) {
    for (ceres::ResidualBlockId id : g.blocks) {
      if (in_problem.count(id) == 0) {
        return Status::Error("gauge spec: group '" + g.name + "' has a residual block the problem does not have");
      }
      if (!grouped.insert(id).second) {
        return Status::Error("gauge spec: group '" + g.name + "' has a residual block of another group");
      }
    }
  }
  ProblemGaugeSpec::Group other{"other residuals", {}};
  for (ceres::ResidualBlockId id : all) {
    if (grouped.count(id) == 0) other.blocks.push_back(id);
  }
  if (!other.blocks.empty()) groups.push_back(std::move(other));

  // A problem borrowing the cost functions, losses and (in tangent
  // coordinates) the manifolds, with every block variable.
  ceres::Problem::Options borrowing;
  borrowing.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  borrowing.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  borrowing.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(borrowing);
  std::vector<double*> order;
  for (const Block& b : blocks) {
    problem.AddParameterBlock(b.values, b.size, ambient ? nullptr : const_cast<ceres::Manifold*>(b.manifold));
    order.push_back(b.values);
  }
  std::vector<GroupJacobian> out;
  for (const ProblemGaugeSpec::Group& g : groups) {
    ceres::Problem::EvaluateOptions eval;
    eval.parameter_blocks = order;
    for (ceres::ResidualBlockId id : g.blocks) {
      std::vector<double*> params;
      posed->GetParameterBlocksForResidualBlock(id, &params);
      eval.residual_blocks.push_back(
          problem.AddResidualBlock(const_cast<ceres::CostFunction*>(posed->GetCostFunctionForResidualBlock(id)),
                                   const_cast<ceres::LossFunction*>(posed->GetLossFunctionForResidualBlock(id)),
                                   params));
    }
    GroupJacobian gj{g.name, {}, 0.0};
    if (!eval.residual_blocks.empty() && !problem.Evaluate(eval, nullptr, nullptr, nullptr, &gj.J)) {
      return Status::Error("residual group '" + g.name + "' could not be evaluated at the current values");
    }
    if (eval.residual_blocks.empty()) {
      gj.J.num_rows = 0;
      gj.J.num_cols = std::accumulate(blocks.begin(), blocks.end(), 0,
                                      [ambient](int n, const Block& b) { return n + (ambient ? b.size : b.tangent); });
      gj.J.rows = {0};
    }
    for (double v : gj.J.values) gj.frobenius += v * v;
    gj.frobenius = std::sqrt(gj.frobenius);
    out.push_back(std::move(gj));
  }
  return out;
}

// The variable columns of the stacked group Jacobians in tangent coordinates.
ceres::CRSMatrix VariableJacobian(const std::vector<GroupJacobian>& groups, const std::vector<Block>& blocks,
                                  int variable_columns) {
  std::vector<int> var_of_all;
  for (const Block& b : blocks) {
    for (int i = 0; i < b.tangent; ++i) var_of_all.push_back(b.constant ? -1 : b.offset_var + i);
  }
  ceres::CRSMatrix J;
  J.num_cols = variable_columns;
  J.rows = {0};
  for (const GroupJacobian& g : groups) {
    for (int r = 0; r < g.J.num_rows; ++r) {
      for (int k = g.J.rows[static_cast<std::size_t>(r)]; k < g.J.rows[static_cast<std::size_t>(r) + 1]; ++k) {
        const int c = var_of_all[static_cast<std::size_t>(g.J.cols[static_cast<std::size_t>(k)])];
        if (c < 0) continue;
        J.cols.push_back(c);
        J.values.push_back(g.J.values[static_cast<std::size_t>(k)]);
      }
      J.rows.push_back(static_cast<int>(J.cols.size()));
      ++J.num_rows;
    }
  }
  return J;
}

// A candidate in ambient coordinates over all blocks, in tangent coordinates
// over the variable ones, and what holds it.
struct TangentCandidate {
  Eigen::VectorXd ambient, var;
  std::vector<std::string> held_by;
};

StatusOr<TangentCandidate> ToTangent(const CandidateDirection& c, const std::vector<Block>& blocks,
                                     int ambient_size, int variable_columns) {
  TangentCandidate t{Eigen::VectorXd::Zero(ambient_size), Eigen::VectorXd::Zero(variable_columns), {}};
  std::size_t matched = 0;
  for (const Block& b : blocks) {  // in the problem's order
    const auto it = c.derivative.find(b.values);
    if (it == c.derivative.end()) continue;
    ++matched;
    const Eigen::VectorXd& d = it->second;
    if (d.size() != b.size) {
      return Status::Error("candidate '" + c.name + "': derivative of block '" + b.name + "' has " +
                           std::to_string(d.size()) + " entries, the block " + std::to_string(b.size));
    }
    if (!d.allFinite()) return Status::Error("candidate '" + c.name + "': derivative of '" + b.name + "' is not finite");
    Eigen::VectorXd g = d;
    if (b.manifold != nullptr) {
      RowMatrix minus(b.tangent, b.size), plus(b.size, b.tangent);
      b.manifold->MinusJacobian(b.values, minus.data());
      b.manifold->PlusJacobian(b.values, plus.data());
      g = minus * d;
      if ((plus * g - d).norm() > kReproduced * d.norm()) t.held_by.push_back("the manifold of " + b.name);
    }
    if (b.constant && d.norm() > 0.0) t.held_by.push_back("constant block " + b.name);
    t.ambient.segment(b.offset_ambient, b.size) = d;
    if (!b.constant) t.var.segment(b.offset_var, b.tangent) = g;
  }
  if (matched != c.derivative.size()) {
    return Status::Error("candidate '" + c.name + "': moves a block that is not in the problem");
  }
  return t;
}

std::string ColumnName(const std::vector<Block>& blocks, int var_column) {
  for (const Block& b : blocks) {
    if (!b.constant && var_column >= b.offset_var && var_column < b.offset_var + b.tangent) {
      return b.name + "[" + std::to_string(var_column - b.offset_var) + "]";
    }
  }
  return "column " + std::to_string(var_column);
}

// "+0.71 pose_2[0] -0.71 landmark_4[1]": the components above a tenth of the largest, at most four.
std::string Describe(const Eigen::VectorXd& w, const std::vector<Block>& blocks) {
  std::vector<int> order(static_cast<std::size_t>(w.size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&w](int a, int b) { return std::abs(w[a]) > std::abs(w[b]); });
  std::string s;
  for (std::size_t i = 0; i < order.size() && i < 4; ++i) {
    const double v = w[order[i]];
    if (std::abs(v) < 0.1 * std::abs(w[order[0]])) break;
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%+.2f ", v);
    s += (s.empty() ? "" : " ") + std::string(buf) + ColumnName(blocks, order[i]);
  }
  return s;
}

// A null direction outside the free candidates' span: as a combination of
// all candidates when it lies in their span (a rotation about another point
// is yaw plus translations), else by its components.
std::string DescribeRemainder(const Eigen::VectorXd& w, const Eigen::MatrixXd& candidates,
                              const std::vector<CandidateDirection>& named, const std::vector<Block>& blocks,
                              const ProblemGaugeOptions& options) {
  if (candidates.cols() > 0) {
    const Eigen::VectorXd a = candidates.completeOrthogonalDecomposition().solve(w);
    if ((candidates * a - w).norm() < options.angle_tolerance_rad && a.cwiseAbs().maxCoeff() > 0.0) {
      const Eigen::VectorXd unit = a / a.cwiseAbs().maxCoeff();
      std::string s = "combination";
      for (Eigen::Index i = 0; i < unit.size(); ++i) {
        if (std::abs(unit[i]) < 1e-6) continue;
        char buf[32];
        std::snprintf(buf, sizeof(buf), " %+.3g ", unit[i]);
        s += buf + named[static_cast<std::size_t>(i)].name;
      }
      return s;
    }
  }
  return Describe(w, blocks);
}

Eigen::MatrixXd Orthonormal(const Eigen::MatrixXd& A) {
  if (A.cols() == 0) return A;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU);
  Eigen::Index rank = 0;
  const double top = svd.singularValues().size() > 0 ? svd.singularValues()[0] : 0.0;
  while (rank < svd.singularValues().size() && svd.singularValues()[rank] > 1e-9 * top) ++rank;
  return svd.matrixU().leftCols(rank);
}

double WeakLimit(const std::string& unit, const ProblemGaugeOptions& o) {
  if (unit == "m") return o.weak_translation_m;
  if (unit == "rad") return o.weak_rotation_rad;
  if (unit == "1") return o.weak_scale;
  return o.weak_other;
}

ProblemGaugeEntry Classify(const CandidateDirection& c, const TangentCandidate& t,
                           const std::vector<GroupJacobian>& ambient_groups, const ceres::CRSMatrix& J_var,
                           const Eigen::MatrixXd& N, const Eigen::MatrixXd& N_and_weak,
                           const ProblemGaugeOptions& options) {
  ProblemGaugeEntry e;
  e.name = c.name;
  e.unit = c.unit;
  if (t.var.norm() == 0.0) {
    e.fixed_by = t.held_by;
    e.angle_to_null_space_rad = kPi / 2;
    return e;  // held
  }
  e.angle_to_null_space_rad = AngleToSubspace(t.var, N);
  if (e.angle_to_null_space_rad < options.angle_tolerance_rad) {
    e.status = GaugeStatus::kFree;
    e.std = kInf;
    return e;
  }
  for (const GroupJacobian& g : ambient_groups) {
    if (Multiply(g.J, t.ambient).norm() > kSees * g.frobenius * t.ambient.norm()) e.fixed_by.push_back(g.name);
  }
  e.fixed_by.insert(e.fixed_by.end(), t.held_by.begin(), t.held_by.end());
  const double information = Multiply(J_var, t.var).norm();
  e.std = t.held_by.empty() ? (information > 0.0 ? 1.0 / information : kInf) : 0.0;
  const bool weak = N_and_weak.cols() > N.cols() && AngleToSubspace(t.var, N_and_weak) < options.angle_tolerance_rad;
  e.status = weak || e.std > WeakLimit(c.unit, options) ? GaugeStatus::kWeaklyFixed : GaugeStatus::kFixed;
  return e;
}

}  // namespace

ProblemGaugeSpec& ProblemGaugeSpec::AddPoint(double* p_w, std::string name) {
  tagged_.push_back({p_w, Role::kPoint, std::move(name)});
  return *this;
}

ProblemGaugeSpec& ProblemGaugeSpec::AddVelocity(double* v_w, std::string name) {
  tagged_.push_back({v_w, Role::kVelocity, std::move(name)});
  return *this;
}

ProblemGaugeSpec& ProblemGaugeSpec::AddAttitude(double* rotation, RotationStorage storage,
                                                RotationDirection direction, std::string name) {
  tagged_.push_back({rotation, Role::kAttitude, std::move(name), storage, direction});
  return *this;
}

ProblemGaugeSpec& ProblemGaugeSpec::AddWorldToBodyPose(double* rotation, double* t_bw, RotationStorage storage,
                                                       std::string name) {
  AddAttitude(rotation, storage, RotationDirection::kWorldToBody, name + ".R_bw");
  tagged_.push_back({t_bw, Role::kWorldToBodyTranslation, name + ".t_bw", storage,
                     RotationDirection::kWorldToBody, rotation});
  return *this;
}

ProblemGaugeSpec& ProblemGaugeSpec::AddResidualGroup(std::string name, std::vector<ceres::ResidualBlockId> blocks) {
  groups_.push_back({std::move(name), std::move(blocks)});
  return *this;
}

ProblemGaugeSpec& ProblemGaugeSpec::AddCandidate(CandidateDirection candidate) {
  candidates_.push_back(std::move(candidate));
  return *this;
}

ProblemGaugeSpec& ProblemGaugeSpec::WorldMotions(bool on) {
  world_motions_ = on;
  return *this;
}

ProblemGaugeSpec& ProblemGaugeSpec::Name(const double* block, std::string name) {
  names_[block] = std::move(name);
  return *this;
}

StatusOr<ProblemGaugeReport> AnalyzeProblemGauges(ceres::Problem* problem, const ProblemGaugeSpec& spec,
                                                  const ProblemGaugeOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (problem == nullptr || problem->NumResidualBlocks() == 0) {
    return Status::Error("gauge analysis: the problem has no residual blocks");
  }
  if (Status s = CheckSpec(*problem, spec); !s.ok()) return s;
  const std::vector<Block> blocks = Blocks(*problem, spec);
  ProblemGaugeReport report;
  int ambient_size = 0;
  for (const Block& b : blocks) {
    ambient_size += b.size;
    report.columns += b.constant ? 0 : b.tangent;
    ++(b.constant ? report.constant_blocks : report.parameter_blocks);
  }
  if (report.columns == 0) return Status::Error("gauge analysis: every parameter block is constant");

  StatusOr<std::vector<GroupJacobian>> tangent = GroupJacobians(problem, spec, blocks, /*ambient=*/false);
  if (!tangent.ok()) return tangent.status();
  StatusOr<std::vector<GroupJacobian>> ambient = GroupJacobians(problem, spec, blocks, /*ambient=*/true);
  if (!ambient.ok()) return ambient.status();
  const ceres::CRSMatrix J_var = VariableJacobian(tangent.value(), blocks, report.columns);
  report.rows = J_var.num_rows;
  StatusOr<JacobianNullSpace> null_space = ComputeJacobianNullSpace(J_var, options.null_space);
  if (!null_space.ok()) return Status::Error("gauge analysis: " + null_space.status().message());
  report.null_space = std::move(null_space).value();
  const Eigen::MatrixXd& N = report.null_space.basis;
  Eigen::MatrixXd N_and_weak(N.rows(), N.cols() + report.null_space.weak.cols());
  N_and_weak << N, report.null_space.weak;
  N_and_weak = Orthonormal(N_and_weak);

  std::vector<CandidateDirection> candidates = spec.world_motions() ? internal::WorldMotions(spec) : std::vector<CandidateDirection>{};
  candidates.insert(candidates.end(), spec.candidates().begin(), spec.candidates().end());
  Eigen::MatrixXd all(report.columns, static_cast<Eigen::Index>(candidates.size()));
  std::vector<Eigen::Index> free;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    StatusOr<TangentCandidate> t = ToTangent(candidates[i], blocks, ambient_size, report.columns);
    if (!t.ok()) return t.status();
    all.col(static_cast<Eigen::Index>(i)) = t.value().var;
    report.gauges.push_back(Classify(candidates[i], t.value(), ambient.value(), J_var, N, N_and_weak, options));
    if (report.gauges.back().status == GaugeStatus::kFree) free.push_back(static_cast<Eigen::Index>(i));
  }
  const Eigen::MatrixXd Q = Orthonormal(all(Eigen::all, free));
  report.max_principal_angle_rad = MaxPrincipalAngle(Q, N);
  if (N.cols() > 0) {
    const Eigen::MatrixXd outside = N - Q * (Q.transpose() * N);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(outside, Eigen::ComputeThinU);
    for (Eigen::Index i = 0; i < svd.singularValues().size(); ++i) {
      if (svd.singularValues()[i] <= kOutside) continue;
      report.unexplained.push_back(DescribeRemainder(svd.matrixU().col(i), all, candidates, blocks, options));
    }
  }
  for (Eigen::Index i = 0; i < report.null_space.weak.cols(); ++i) {
    report.weak.push_back(Describe(report.null_space.weak.col(i), blocks));
  }
  if (!report.weak.empty()) {
    report.warnings.push_back(std::to_string(report.weak.size()) +
                              " direction(s) under the rank tolerance without a clear gap: reported weak, "
                              "not null");
  }
  if (!report.unexplained.empty()) {
    report.warnings.push_back(std::to_string(report.unexplained.size()) +
                              " null direction(s) that no candidate explains");
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::string ProblemGaugeReport::Text() const {
  std::string s;
  char line[256];
  std::snprintf(line, sizeof(line), "Jacobian %d x %d (%d variable blocks, %d constant): nullity %d, %d weak\n",
                rows, columns, parameter_blocks, constant_blocks, null_space.nullity(),
                static_cast<int>(weak.size()));
  s += line;
  std::snprintf(line, sizeof(line), "%-16s %-13s %12s %12s  %s\n", "gauge", "status", "angle [rad]", "std", "fixed by");
  s += line;
  for (const ProblemGaugeEntry& e : gauges) {
    std::string by;
    for (const std::string& b : e.fixed_by) by += (by.empty() ? "" : ", ") + b;
    std::snprintf(line, sizeof(line), "%-16s %-13s %12.2e %12.3g  %s\n", e.name.c_str(), ToString(e.status).c_str(),
                  e.angle_to_null_space_rad, e.std, by.empty() ? "-" : by.c_str());
    s += line;
  }
  std::snprintf(line, sizeof(line), "free candidates vs null space: largest principal angle %.2e rad\n",
                max_principal_angle_rad);
  s += line;
  for (const std::string& u : unexplained) s += "unexplained null direction: " + u + "\n";
  for (const std::string& w : weak) s += "weak direction: " + w + "\n";
  for (const std::string& w : warnings) s += "warning: " + w + "\n";
  return s;
}

}  // namespace obslam
