#include "obslam/diagnostics/problem_gauges.h"

#include <cmath>
#include <memory>
#include <random>

#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>
#include <ceres/rotation.h>
#include <gtest/gtest.h>

#include "obslam/core/so3.h"

namespace obslam {
namespace {

// A pose-and-landmark problem of a user's own: poses (rotation block and
// translation block, stored as `storage` in `direction`), landmarks in the
// world, relative-position or bearing observations of every landmark from
// every pose, optionally an accelerometer-at-rest tilt factor per pose and a
// prior on the first position. Measurements are exact: the Jacobian is taken
// at the truth.
constexpr double kGravity = 9.81;  // ENU, z up

// The rotation of a block of N = 3 (angle-axis) or 4 (quaternion) parameters.
template <int N, typename T>
void RotationMatrix(const T* r, RotationStorage storage, T R[9]) {
  if constexpr (N == 3) {
    ceres::AngleAxisToRotationMatrix(r, ceres::RowMajorAdapter3x3(R));
  } else if (storage == RotationStorage::kQuaternionWxyz) {
    ceres::QuaternionToRotation(r, ceres::RowMajorAdapter3x3(R));
  } else {
    const T wxyz[4] = {r[3], r[0], r[1], r[2]};
    ceres::QuaternionToRotation(wxyz, ceres::RowMajorAdapter3x3(R));
  }
}

// p_b of a world point m under the pose (r, t).
template <int N, typename T>
void ToBody(const T* r, const T* t, const T* m, RotationStorage storage, RotationDirection direction, T p_b[3]) {
  T R[9];
  RotationMatrix<N>(r, storage, R);
  for (int i = 0; i < 3; ++i) {
    if (direction == RotationDirection::kBodyToWorld) {  // R = R_wb, t = p_wb: p_b = R^T (m - t)
      p_b[i] = R[0 + i] * (m[0] - t[0]) + R[3 + i] * (m[1] - t[1]) + R[6 + i] * (m[2] - t[2]);
    } else {  // R = R_bw, t = t_bw: p_b = R m + t
      p_b[i] = R[3 * i] * m[0] + R[3 * i + 1] * m[1] + R[3 * i + 2] * m[2] + t[i];
    }
  }
}

template <int N>
struct Observation {
  RotationStorage storage;
  RotationDirection direction;
  Eigen::Vector3d z;
  bool bearing;
  template <typename T>
  bool operator()(const T* r, const T* t, const T* m, T* residual) const {
    T p_b[3];
    ToBody<N>(r, t, m, storage, direction, p_b);
    T scale = T(1.0);
    if (bearing) scale = T(1.0) / sqrt(p_b[0] * p_b[0] + p_b[1] * p_b[1] + p_b[2] * p_b[2]);
    for (int i = 0; i < 3; ++i) residual[i] = p_b[i] * scale - T(z[i]);
    return true;
  }
};

// Specific force at rest in the body: R_bw (0, 0, g).
template <int N>
struct Tilt {
  RotationStorage storage;
  RotationDirection direction;
  Eigen::Vector3d z;
  template <typename T>
  bool operator()(const T* r, T* residual) const {
    T R[9];
    RotationMatrix<N>(r, storage, R);
    for (int i = 0; i < 3; ++i) {
      const T f = direction == RotationDirection::kBodyToWorld ? R[6 + i] : R[3 * i + 2];
      residual[i] = f * T(kGravity) - T(z[i]);
    }
    return true;
  }
};

struct PositionPrior {
  Eigen::Vector3d mean;
  double sigma;
  template <typename T>
  bool operator()(const T* p, T* residual) const {
    for (int i = 0; i < 3; ++i) residual[i] = (p[i] - T(mean[i])) / T(sigma);
    return true;
  }
};

struct Flight {
  RotationStorage storage = RotationStorage::kQuaternionWxyz;
  RotationDirection direction = RotationDirection::kBodyToWorld;
  bool bearing = false;
  bool tilt = false;
  double prior_sigma_m = 0.0;  // > 0: a prior on the first position
  int poses = 5;
  int landmarks = 8;
  unsigned seed = 1;
};

class UserProblem {
 public:
  explicit UserProblem(const Flight& f) : f_(f) {
    std::mt19937 rng(f.seed);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int k = 0; k < f.poses; ++k) {
      const Eigen::Matrix3d R_wb = Exp(Eigen::Vector3d(0.2 * n(rng), 0.2 * n(rng), 1.5 * n(rng)));
      const Eigen::Vector3d p_wb(10.0 * n(rng) + 3.0 * k, 10.0 * n(rng), 5.0 * n(rng) + 20.0);
      const Eigen::Matrix3d R = f.direction == RotationDirection::kBodyToWorld ? R_wb : R_wb.transpose();
      const Eigen::Vector3d t = f.direction == RotationDirection::kBodyToWorld ? p_wb : Eigen::Vector3d(-R_wb.transpose() * p_wb);
      rotations_.push_back(Store(R));
      translations_.push_back(t);
    }
    for (int l = 0; l < f.landmarks; ++l) landmarks_.emplace_back(30.0 * n(rng), 30.0 * n(rng), 3.0 * n(rng));
    for (int k = 0; k < f.poses; ++k) {
      if (f.storage == RotationStorage::kQuaternionWxyz) {
        problem_.AddParameterBlock(rotations_[k].data(), 4, new ceres::QuaternionManifold);
      } else if (f.storage == RotationStorage::kQuaternionXyzw) {
        problem_.AddParameterBlock(rotations_[k].data(), 4, new ceres::EigenQuaternionManifold);
      }
      if (f.storage == RotationStorage::kAngleAxis) {
        AddFactors<3>(k);
      } else {
        AddFactors<4>(k);
      }
    }
    if (f.prior_sigma_m > 0.0) {
      prior_ids_.push_back(problem_.AddResidualBlock(
          new ceres::AutoDiffCostFunction<PositionPrior, 3, 3>(
              new PositionPrior{translations_[0], f.prior_sigma_m}),
          nullptr, translations_[0].data()));
    }
  }

  // The observations of every landmark and the tilt factor of pose k, for
  // rotation blocks of N parameters.
  template <int N>
  void AddFactors(int k) {
    for (int l = 0; l < f_.landmarks; ++l) {
      Eigen::Vector3d p_b;
      ToBody<N>(rotation(k), translation(k), landmark(l), f_.storage, f_.direction, p_b.data());
      const Observation<N> o{f_.storage, f_.direction, f_.bearing ? Eigen::Vector3d(p_b.normalized()) : p_b,
                             f_.bearing};
      cost_ids_.push_back(problem_.AddResidualBlock(
          new ceres::AutoDiffCostFunction<Observation<N>, 3, N, 3, 3>(new Observation<N>(o)), nullptr, rotation(k),
          translation(k), landmark(l)));
    }
    if (!f_.tilt) return;
    Tilt<N> tilt{f_.storage, f_.direction, Eigen::Vector3d::Zero()};
    tilt(rotation(k), tilt.z.data());  // the exact reading: residual at z = 0
    tilt_ids_.push_back(problem_.AddResidualBlock(new ceres::AutoDiffCostFunction<Tilt<N>, 3, N>(new Tilt<N>(tilt)),
                                                  nullptr, rotation(k)));
  }

  ceres::Problem* problem() { return &problem_; }
  double* rotation(int k) { return rotations_[static_cast<std::size_t>(k)].data(); }
  double* translation(int k) { return translations_[static_cast<std::size_t>(k)].data(); }
  double* landmark(int l) { return landmarks_[static_cast<std::size_t>(l)].data(); }

  ProblemGaugeSpec Spec() {
    ProblemGaugeSpec spec;
    for (int k = 0; k < f_.poses; ++k) {
      const std::string name = "pose_" + std::to_string(k);
      if (f_.direction == RotationDirection::kBodyToWorld) {
        spec.AddAttitude(rotation(k), f_.storage, f_.direction, name + ".R_wb").AddPoint(translation(k), name + ".p");
      } else {
        spec.AddWorldToBodyPose(rotation(k), translation(k), f_.storage, name);
      }
    }
    for (int l = 0; l < f_.landmarks; ++l) spec.AddPoint(landmark(l), "landmark_" + std::to_string(l));
    spec.AddResidualGroup("landmark observations", cost_ids_);
    if (!tilt_ids_.empty()) spec.AddResidualGroup("gravity", tilt_ids_);
    if (!prior_ids_.empty()) spec.AddResidualGroup("prior", prior_ids_);
    return spec;
  }

 private:
  Eigen::VectorXd Store(const Eigen::Matrix3d& R) const {
    if (f_.storage == RotationStorage::kAngleAxis) return Log(R);
    const Eigen::Quaterniond q(R);
    Eigen::VectorXd v(4);
    if (f_.storage == RotationStorage::kQuaternionWxyz) {
      v << q.w(), q.x(), q.y(), q.z();
    } else {
      v << q.x(), q.y(), q.z(), q.w();
    }
    return v;
  }

  Flight f_;
  ceres::Problem problem_;
  std::vector<Eigen::VectorXd> rotations_;
  std::vector<Eigen::Vector3d> translations_, landmarks_;
  std::vector<ceres::ResidualBlockId> cost_ids_, tilt_ids_, prior_ids_;
};

const ProblemGaugeEntry& Entry(const ProblemGaugeReport& r, const std::string& name) {
  for (const ProblemGaugeEntry& e : r.gauges) {
    if (e.name == name) return e;
  }
  ADD_FAILURE() << "no entry " << name;
  static const ProblemGaugeEntry kNone;
  return kNone;
}

ProblemGaugeReport Analyze(UserProblem* p, const ProblemGaugeSpec& spec) {
  StatusOr<ProblemGaugeReport> r = AnalyzeProblemGauges(p->problem(), spec);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return r.ok() ? r.value() : ProblemGaugeReport{};
}

const char* const kRigid[6] = {"translation_x", "translation_y", "translation_z", "roll", "pitch", "yaw"};

// Every storage and direction, on three random flights (seeds 1, 12, 23):
// relative positions see no rigid motion of the world, and the metric
// measurements fix the scale. The six rigid candidates span the null space exactly (directions,
// not only the count).
TEST(ProblemGauges, RelativePositionsLeaveTheSixRigidMotionsFreeInEveryConvention) {
  const RotationStorage storages[] = {RotationStorage::kQuaternionWxyz, RotationStorage::kQuaternionXyzw,
                                      RotationStorage::kAngleAxis};
  const RotationDirection directions[] = {RotationDirection::kBodyToWorld, RotationDirection::kWorldToBody};
  for (int c = 0; c < 3 * 3 * 2; ++c) {
    Flight f;
    f.seed = 1u + 11u * static_cast<unsigned>(c / 6);
    f.storage = storages[(c / 2) % 3];
    f.direction = directions[c % 2];
    SCOPED_TRACE(c);
    UserProblem p(f);
    const ProblemGaugeReport r = Analyze(&p, p.Spec());
    EXPECT_EQ(r.null_space.nullity(), 6);
    for (const char* name : kRigid) {
      EXPECT_EQ(Entry(r, name).status, GaugeStatus::kFree) << name;
      EXPECT_LT(Entry(r, name).angle_to_null_space_rad, 1e-8) << name;
    }
    const ProblemGaugeEntry& scale = Entry(r, "scale");
    EXPECT_EQ(scale.status, GaugeStatus::kFixed);
    EXPECT_EQ(scale.fixed_by, std::vector<std::string>{"landmark observations"});
    EXPECT_GT(scale.angle_to_null_space_rad, 0.1);
    EXPECT_LT(r.max_principal_angle_rad, 1e-8);
    EXPECT_TRUE(r.unexplained.empty());
    EXPECT_TRUE(r.warnings.empty());
  }
}

// A wrong convention is caught by the directions: tagging R_wb as R_bw makes
// the rotation candidates leave the null space.
TEST(ProblemGauges, AMistaggedAttitudeConventionIsNotFree) {
  UserProblem p(Flight{});
  ProblemGaugeSpec spec;
  for (int k = 0; k < 5; ++k) {
    spec.AddAttitude(p.rotation(k), RotationStorage::kQuaternionWxyz, RotationDirection::kWorldToBody, "R")
        .AddPoint(p.translation(k), "p");
  }
  for (int l = 0; l < 8; ++l) spec.AddPoint(p.landmark(l), "m");
  const ProblemGaugeReport r = Analyze(&p, spec);
  EXPECT_EQ(Entry(r, "translation_x").status, GaugeStatus::kFree);
  EXPECT_NE(Entry(r, "yaw").status, GaugeStatus::kFree);
  EXPECT_GT(Entry(r, "yaw").angle_to_null_space_rad, 1e-3);
  EXPECT_EQ(r.unexplained.size(), 3u);  // the true rotations, not explained by these candidates
}

TEST(ProblemGauges, GravityFixesRollAndPitchAndNothingElse) {
  for (RotationDirection direction : {RotationDirection::kBodyToWorld, RotationDirection::kWorldToBody}) {
    Flight f;
    f.tilt = true;
    f.direction = direction;
    f.storage = RotationStorage::kAngleAxis;
    UserProblem p(f);
    const ProblemGaugeReport r = Analyze(&p, p.Spec());
    EXPECT_EQ(r.null_space.nullity(), 4);
    for (const char* name : {"roll", "pitch"}) {
      EXPECT_EQ(Entry(r, name).status, GaugeStatus::kFixed) << name;
      EXPECT_EQ(Entry(r, name).fixed_by, std::vector<std::string>{"gravity"}) << name;
    }
    for (const char* name : {"translation_x", "translation_y", "translation_z", "yaw"}) {
      EXPECT_EQ(Entry(r, name).status, GaugeStatus::kFree) << name;
    }
    EXPECT_LT(r.max_principal_angle_rad, 1e-8);
    EXPECT_TRUE(r.unexplained.empty());
  }
}

// A prior of sigma on the first position: a rigid translation moves only
// that residual, by 1 / sigma per metre, so the implied std is sigma. The
// rotations about the first position stay free: outside the candidates (they
// turn about the origin) but in their span, and named so.
TEST(ProblemGauges, APositionPriorFixesTheTranslationsWithItsSigma) {
  Flight f;
  f.prior_sigma_m = 0.5;
  UserProblem p(f);
  const ProblemGaugeReport r = Analyze(&p, p.Spec());
  EXPECT_EQ(r.null_space.nullity(), 3);
  for (const char* name : {"translation_x", "translation_y", "translation_z"}) {
    const ProblemGaugeEntry& e = Entry(r, name);
    EXPECT_EQ(e.status, GaugeStatus::kFixed);
    EXPECT_EQ(e.fixed_by, std::vector<std::string>{"prior"});
    EXPECT_NEAR(e.std, 0.5, 1e-12);
  }
  ASSERT_EQ(r.unexplained.size(), 3u);
  for (const std::string& u : r.unexplained) EXPECT_EQ(u.rfind("combination", 0), 0u) << u;
  // Weak when the prior is too wide to mean anything.
  Flight wide = f;
  wide.prior_sigma_m = 1e5;
  UserProblem q(wide);
  EXPECT_EQ(Entry(Analyze(&q, q.Spec()), "translation_x").status, GaugeStatus::kWeaklyFixed);
}

TEST(ProblemGauges, AConstantFirstPoseHoldsEveryRigidMotion) {
  UserProblem p(Flight{});
  p.problem()->SetParameterBlockConstant(p.rotation(0));
  p.problem()->SetParameterBlockConstant(p.translation(0));
  const ProblemGaugeReport r = Analyze(&p, p.Spec());
  EXPECT_EQ(r.null_space.nullity(), 0);
  EXPECT_EQ(r.constant_blocks, 2);
  EXPECT_EQ(Entry(r, "translation_y").fixed_by, std::vector<std::string>{"constant block pose_0.p"});
  // Rotations move both blocks of the first pose; the observations do not see
  // the whole motion, so they are not named.
  EXPECT_EQ(Entry(r, "yaw").fixed_by,
            (std::vector<std::string>{"constant block pose_0.R_wb", "constant block pose_0.p"}));
  EXPECT_EQ(Entry(r, "yaw").std, 0.0);
}

// A SubsetManifold that holds x and y of the first position: translation z
// and the rotations about the first position are free.
TEST(ProblemGauges, AManifoldThatHoldsCoordinatesIsNamed) {
  UserProblem p(Flight{});
  p.problem()->SetManifold(p.translation(0), new ceres::SubsetManifold(3, {0, 1}));
  const ProblemGaugeReport r = Analyze(&p, p.Spec());
  EXPECT_EQ(r.null_space.nullity(), 4);
  EXPECT_EQ(Entry(r, "translation_z").status, GaugeStatus::kFree);
  EXPECT_EQ(Entry(r, "translation_x").status, GaugeStatus::kFixed);
  EXPECT_EQ(Entry(r, "translation_x").fixed_by, std::vector<std::string>{"the manifold of pose_0.p"});
  EXPECT_EQ(r.unexplained.size(), 3u);
}

TEST(ProblemGauges, BearingsLeaveTheScaleFreeToo) {
  Flight f;
  f.bearing = true;
  f.storage = RotationStorage::kQuaternionXyzw;
  UserProblem p(f);
  const ProblemGaugeReport r = Analyze(&p, p.Spec());
  EXPECT_EQ(r.null_space.nullity(), 7);
  EXPECT_EQ(Entry(r, "scale").status, GaugeStatus::kFree);
  EXPECT_LT(Entry(r, "scale").angle_to_null_space_rad, 1e-8);
  EXPECT_LT(r.max_principal_angle_rad, 1e-8);
  EXPECT_TRUE(r.unexplained.empty());
}

// A user's candidate, built by central differences of the world rotated
// about z (every block transformed exactly, in its own parameters), agrees
// with the built-in yaw; an unobserved landmark's axes are null directions
// no world motion explains, and a candidate moving it alone is free.
TEST(ProblemGauges, UserCandidatesAndAnUnobservedLandmark) {
  Flight f;
  f.direction = RotationDirection::kWorldToBody;
  UserProblem p(f);
  Eigen::Vector3d lonely(1.0, 2.0, 3.0);
  p.problem()->AddParameterBlock(lonely.data(), 3);
  ProblemGaugeSpec spec = p.Spec();
  spec.Name(lonely.data(), "lonely");
  const double h = 1e-5;
  CandidateDirection yaw{"numeric yaw", "rad", {}};
  for (int k = 0; k < 5; ++k) {
    // R_bw -> R_bw Rz(-a): quaternion q -> q * q_z(-a).
    const Eigen::Map<Eigen::Vector4d> wxyz(p.rotation(k));
    const Eigen::Quaterniond q(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
    const auto turned = [&](double a) {
      const Eigen::Quaterniond r = q * Eigen::Quaterniond(Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitZ()));
      return Eigen::Vector4d(r.w(), r.x(), r.y(), r.z());
    };
    yaw.derivative[p.rotation(k)] = (turned(h) - turned(-h)) / (2 * h);
  }
  for (int l = 0; l < 8; ++l) {
    const Eigen::Vector3d m(p.landmark(l));
    const auto turned = [&](double a) { return Eigen::Vector3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) * m); };
    yaw.derivative[p.landmark(l)] = (turned(h) - turned(-h)) / (2 * h);
  }
  spec.AddCandidate(yaw);
  spec.AddCandidate({"lonely_x", "m", {{lonely.data(), Eigen::Vector3d::UnitX()}}});
  const ProblemGaugeReport r = Analyze(&p, spec);
  EXPECT_EQ(r.null_space.nullity(), 9);
  EXPECT_EQ(Entry(r, "numeric yaw").status, GaugeStatus::kFree);
  EXPECT_LT(Entry(r, "numeric yaw").angle_to_null_space_rad, 1e-8);
  EXPECT_EQ(Entry(r, "lonely_x").status, GaugeStatus::kFree);
  ASSERT_EQ(r.unexplained.size(), 2u);
  for (const std::string& u : r.unexplained) EXPECT_NE(u.find("lonely["), std::string::npos) << u;
  EXPECT_EQ(r.warnings.size(), 1u);
}

TEST(ProblemGauges, BadSpecsAreErrorsNotCrashes) {
  UserProblem p(Flight{});
  double stranger[3] = {0, 0, 0};
  const auto message = [&p](const ProblemGaugeSpec& spec) {
    StatusOr<ProblemGaugeReport> r = AnalyzeProblemGauges(p.problem(), spec);
    return r.ok() ? std::string("ok") : r.status().message();
  };
  EXPECT_NE(message(ProblemGaugeSpec().AddPoint(stranger, "s")).find("'s' is not a parameter block"),
            std::string::npos);
  EXPECT_NE(message(ProblemGaugeSpec().AddPoint(p.rotation(0), "q")).find("has 4 parameters, its role needs 3"),
            std::string::npos);
  EXPECT_NE(message(ProblemGaugeSpec().AddPoint(p.landmark(0), "m").AddVelocity(p.landmark(0), "v"))
                .find("'v' has two roles"),
            std::string::npos);
  ProblemGaugeSpec twice = p.Spec();
  std::vector<ceres::ResidualBlockId> ids;
  p.problem()->GetResidualBlocks(&ids);
  twice.AddResidualGroup("again", {ids[0]});
  EXPECT_NE(message(twice).find("group 'again' has a residual block of another group"), std::string::npos);
  EXPECT_NE(message(ProblemGaugeSpec().AddCandidate({"c", "m", {{p.landmark(0), Eigen::Vector2d(1, 0)}}}))
                .find("has 2 entries, the block 3"),
            std::string::npos);
  EXPECT_NE(message(ProblemGaugeSpec().AddCandidate({"c", "m", {{stranger, Eigen::Vector3d(1, 0, 0)}}}))
                .find("not in the problem"),
            std::string::npos);
  ceres::Problem empty;
  EXPECT_FALSE(AnalyzeProblemGauges(&empty, ProblemGaugeSpec()).ok());
  EXPECT_FALSE(AnalyzeProblemGauges(nullptr, ProblemGaugeSpec()).ok());
}

}  // namespace
}  // namespace obslam
