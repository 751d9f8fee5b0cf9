#include "world_motions.h"

#include <Eigen/Geometry>

#include "obslam/core/so3.h"

namespace obslam::internal {

namespace {

// A world motion: translation along e, rotation about e, or scale.
enum class Motion { kTranslation, kRotation, kScale };

Eigen::Quaterniond ReadQuaternion(const double* q, RotationStorage storage) {
  return storage == RotationStorage::kQuaternionWxyz ? Eigen::Quaterniond(q[0], q[1], q[2], q[3])
                                                     : Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
}

Eigen::VectorXd WriteQuaternion(const Eigen::Quaterniond& q, RotationStorage storage) {
  Eigen::VectorXd out(4);
  if (storage == RotationStorage::kQuaternionWxyz) {
    out << q.w(), q.x(), q.y(), q.z();
  } else {
    out << q.x(), q.y(), q.z(), q.w();
  }
  return out;
}

// R_bw of a tagged world-to-body rotation block.
Eigen::Matrix3d RotationOf(const double* r, RotationStorage storage) {
  if (storage == RotationStorage::kAngleAxis) return Exp(Eigen::Vector3d(r[0], r[1], r[2]));
  return ReadQuaternion(r, storage).normalized().toRotationMatrix();
}

// d x / d alpha of an attitude under the world rotation Exp(alpha e):
// R_wb -> Exp(alpha e) R_wb, R_bw -> R_bw Exp(-alpha e).
Eigen::VectorXd AttitudeDerivative(const ProblemGaugeSpec::Tagged& t, const Eigen::Vector3d& e) {
  const bool to_world = t.direction == RotationDirection::kBodyToWorld;
  if (t.storage == RotationStorage::kAngleAxis) {
    // Exp(theta + J_r^{-1} w alpha) = Exp(theta) Exp(alpha w): w = R^T e on
    // the left, w = -e on the right.
    const Eigen::Vector3d theta(t.values[0], t.values[1], t.values[2]);
    const Eigen::Vector3d w = to_world ? Eigen::Vector3d(Exp(theta).transpose() * e) : Eigen::Vector3d(-e);
    return RightJacobianInverse(theta) * w;
  }
  const Eigen::Quaterniond q = ReadQuaternion(t.values, t.storage);
  const Eigen::Quaterniond pure(0.0, e.x(), e.y(), e.z());
  // d/d alpha of q_e(alpha) q = (1/2) (0, e) q; of q q_e(-alpha) = -(1/2) q (0, e).
  const Eigen::Quaterniond d = to_world ? pure * q : q * pure;
  return (to_world ? 0.5 : -0.5) * WriteQuaternion(d, t.storage);
}

// d x / d alpha of a tagged block under a unit world motion (header).
Eigen::VectorXd Derivative(const ProblemGaugeSpec::Tagged& t, Motion motion, const Eigen::Vector3d& e) {
  using Role = ProblemGaugeSpec::Role;
  const Eigen::Map<const Eigen::Vector3d> x(t.values);
  switch (t.role) {
    case Role::kPoint:
      if (motion == Motion::kTranslation) return e;
      return motion == Motion::kRotation ? Eigen::VectorXd(e.cross(x)) : Eigen::VectorXd(x);
    case Role::kVelocity:
      if (motion == Motion::kTranslation) return Eigen::VectorXd::Zero(3);
      return motion == Motion::kRotation ? Eigen::VectorXd(e.cross(x)) : Eigen::VectorXd(x);
    case Role::kAttitude:
      if (motion != Motion::kRotation) return Eigen::VectorXd::Zero(RoleSize(t));
      return AttitudeDerivative(t, e);
    case Role::kWorldToBodyTranslation:
      if (motion == Motion::kTranslation) return -RotationOf(t.rotation, t.storage) * e;
      return motion == Motion::kRotation ? Eigen::VectorXd(Eigen::VectorXd::Zero(3)) : Eigen::VectorXd(x);
  }
  return Eigen::VectorXd::Zero(3);
}

}  // namespace

int RoleSize(const ProblemGaugeSpec::Tagged& t) {
  if (t.role == ProblemGaugeSpec::Role::kAttitude && t.storage != RotationStorage::kAngleAxis) return 4;
  return 3;
}

std::vector<CandidateDirection> WorldMotions(const ProblemGaugeSpec& spec) {
  struct Def {
    const char* name;
    const char* unit;
    Motion motion;
    int axis;
  };
  static const Def kDefs[] = {{"translation_x", "m", Motion::kTranslation, 0},
                              {"translation_y", "m", Motion::kTranslation, 1},
                              {"translation_z", "m", Motion::kTranslation, 2},
                              {"roll", "rad", Motion::kRotation, 0},
                              {"pitch", "rad", Motion::kRotation, 1},
                              {"yaw", "rad", Motion::kRotation, 2},
                              {"scale", "1", Motion::kScale, 0}};
  std::vector<CandidateDirection> out;
  for (const Def& def : kDefs) {
    CandidateDirection c{def.name, def.unit, {}};
    for (const ProblemGaugeSpec::Tagged& t : spec.tagged()) {
      const Eigen::VectorXd d = Derivative(t, def.motion, Eigen::Vector3d::Unit(def.axis));
      if (d.squaredNorm() > 0.0) c.derivative[t.values] = d;
    }
    if (!c.derivative.empty()) out.push_back(std::move(c));
  }
  return out;
}

}  // namespace obslam::internal
