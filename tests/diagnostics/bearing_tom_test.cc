// The time-varying TOM with bearing rows (tom_rows.h, pixel tracks): the
// rows are the linearised bearings, the landmark-eliminated factorisation
// matches the dense matrix (also where a landmark's depth is free), and the
// null space is the gauge of inertial SLAM, plus the metric scale exactly
// when a single camera moves at constant velocity and attitude.

#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "obslam/core/segments_trajectory.h"
#include "obslam/core/yaw_translation.h"
#include "obslam/diagnostics/dense_tom.h"
#include "obslam/diagnostics/gauge_directions.h"
#include "obslam/diagnostics/landmark_eliminated_tom.h"
#include "obslam/diagnostics/numerical_rank.h"
#include "obslam/diagnostics/subspace.h"
#include "obslam/diagnostics/time_varying_observability.h"

namespace obslam {
namespace {

const Eigen::Vector3d kG(0.0, 0.0, -9.81);

// A flight of `segments` (constant specific force each) seen at 10 Hz by
// cameras at `r_bc`, every landmark by every camera at every epoch.
struct BearingFlight {
  NavState x0;
  std::vector<Eigen::Vector3d> landmarks_n;
  StateEpoch first;
  std::vector<StateEpoch> epochs;
};

BearingFlight MakeFlight(const std::vector<SpecificForceSegment>& segments, const std::vector<Eigen::Vector3d>& r_bc,
                         int num_landmarks, std::uint32_t seed) {
  BearingFlight f;
  f.x0.p_n = Eigen::Vector3d(0, 0, 2);
  f.x0.v_n = Eigen::Vector3d(1.5, 0.3, 0.1);
  const SegmentsTrajectory trajectory(f.x0, segments, kG);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int l = 0; l < num_landmarks; ++l) {
    f.landmarks_n.emplace_back(15.0 + 10.0 * u(rng), 8.0 * u(rng), 2.0 + 3.0 * u(rng));
  }
  f.first = {trajectory.start_ns(), f.x0, {}, {}};
  for (TimeNs t = trajectory.start_ns() + FromSeconds(0.1); t <= trajectory.end_ns(); t += FromSeconds(0.1)) {
    StateEpoch e{t, trajectory.Sample(t).state, {}, {}};
    for (int l = 0; l < num_landmarks; ++l) {
      for (const Eigen::Vector3d& camera : r_bc) {
        e.landmarks.push_back(l);
        e.r_bc.push_back(camera);
      }
    }
    f.epochs.push_back(std::move(e));
  }
  return f;
}

Eigen::MatrixXd DenseBearingTom(const BearingFlight& f) {
  DenseTom tom(static_cast<int>(f.landmarks_n.size()));
  AppendTimeVaryingTomRows(f.first, f.epochs, f.landmarks_n, kG, AttitudeSign::kConsistent, &tom);
  return tom.Matrix();
}

// Translations and yaw (yaw_translation.h), in TOM columns.
Eigen::MatrixXd GaugeDirections(const BearingFlight& f) {
  const int L = static_cast<int>(f.landmarks_n.size());
  Eigen::MatrixXd G(9 + 3 * L, 4);
  const Eigen::Matrix<double, 9, 4> x0 = GaugeTangent(f.x0);
  G.topRows<9>() = x0;
  for (int l = 0; l < L; ++l) G.middleRows(9 + 3 * l, 3) = GaugeTangent(f.landmarks_n[static_cast<std::size_t>(l)]);
  return G;
}

// The world scaled about the first camera centre c_0 (gauge_directions.h).
Eigen::VectorXd ScaleDirection(const BearingFlight& f, const Eigen::Vector3d& r_bc) {
  const int L = static_cast<int>(f.landmarks_n.size());
  Eigen::VectorXd n = Eigen::VectorXd::Zero(9 + 3 * L);
  n.segment<3>(3) = f.x0.v_n;
  const Eigen::Vector3d c0 = f.x0.p_n + f.x0.C_nb * r_bc;
  for (int l = 0; l < L; ++l) n.segment<3>(9 + 3 * l) = f.landmarks_n[static_cast<std::size_t>(l)] - c0;
  return n;
}

double RelativeResidual(const Eigen::MatrixXd& Q, const Eigen::VectorXd& n) { return (Q * n).norm() / (Q.norm() * n.norm()); }

const std::vector<SpecificForceSegment> kConstantVelocity = {{6.0, Eigen::Vector3d(0, 0, 9.81)}};
const std::vector<SpecificForceSegment> kManoeuvres = {{2.0, Eigen::Vector3d(0, 0.4, 9.81)},
                                                       {2.0, Eigen::Vector3d(0.3, -0.4, 10.1)},
                                                       {2.0, Eigen::Vector3d(-0.2, 0, 9.6)}};
const Eigen::Vector3d kLeft(0.1, 0.05, 0.0);
const Eigen::Vector3d kRight(0.1, -0.05, 0.0);

// The bearing rows are the first-order change of the direction from the
// camera centre: perturbing x0 and a landmark moves the projected ray
// M(rho) rho' by M [H Phi | I] (dx0, dm).
TEST(BearingTom, RowsAreTheLinearisedBearingsOfThePerturbedFlight) {
  const BearingFlight f = MakeFlight(kManoeuvres, {kLeft}, 2, 3);
  const Eigen::MatrixXd Q = DenseBearingTom(f);
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(15);
  dx << 1e-4, -2e-4, 5e-5, 1e-5, -3e-5, 2e-5, 0, 0, 0, 1e-4, 0, -1e-4, 2e-4, 1e-4, 0;
  NavState x0 = f.x0;
  x0.p_n += dx.head<3>();
  x0.v_n += dx.segment<3>(3);
  const SegmentsTrajectory perturbed(x0, kManoeuvres, kG);
  const StateEpoch& last = f.epochs.back();
  const NavState x = perturbed.Sample(last.t_ns).state;
  const int row = static_cast<int>(Q.rows()) - 4;  // the last epoch's two landmarks, two rows each
  for (int l = 0; l < 2; ++l) {
    const Eigen::Vector3d m = f.landmarks_n[static_cast<std::size_t>(l)];
    const Eigen::Vector3d rho = m - last.state.p_n - last.state.C_nb * kLeft;
    const Eigen::Vector3d rho_perturbed = m + dx.segment<3>(9 + 3 * l) - x.p_n - x.C_nb * kLeft;
    const Eigen::Matrix<double, 2, 3> M = BearingProjection(rho);
    // M rho = 0; M rho' / |rho'| |rho| is the bearing change to first order.
    const Eigen::Vector2d measured = M * rho_perturbed * (rho.norm() / rho_perturbed.norm());
    const Eigen::Vector2d predicted = Q.middleRows(row + 2 * l, 2) * dx;
    EXPECT_LT((measured - predicted).norm(), 1e-3 * predicted.norm() + 1e-12);
  }
}

TEST(BearingTom, EliminationMatchesTheDenseMatrixAndFindsFreeDepths) {
  for (const bool hover_like : {false, true}) {
    BearingFlight f = MakeFlight(kManoeuvres, {kLeft, kRight}, 6, 7);
    if (hover_like) {
      // Landmark 5 seen by one camera at one epoch only: its depth along that
      // ray is free.
      for (std::size_t k = 0; k < f.epochs.size(); ++k) {
        for (int rows = k == 0 ? 1 : 2; rows > 0; --rows) {
          f.epochs[k].landmarks.pop_back();
          f.epochs[k].r_bc.pop_back();
        }
      }
    }
    const Eigen::MatrixXd Q = DenseBearingTom(f);
    LandmarkEliminatedTom eliminated(static_cast<int>(f.landmarks_n.size()));
    AppendTimeVaryingTomRows(f.first, f.epochs, f.landmarks_n, kG, AttitudeSign::kConsistent, &eliminated);
    const RankResult fast = eliminated.Analyze({});
    const RankResult dense = ComputeNumericalRank(Q);
    EXPECT_EQ(fast.rank, dense.rank) << hover_like;
    EXPECT_EQ(fast.nullity(), hover_like ? 5 : 4);
    ASSERT_EQ(fast.nullity(), dense.null_space.cols());
    EXPECT_LT(MaxPrincipalAngle(fast.NullBasis(), dense.NullBasis()), 1e-8);
    if (hover_like) {
      // The free depth: landmark 5 along its one ray, nothing else moving.
      Eigen::VectorXd depth = Eigen::VectorXd::Zero(Q.cols());
      const StateEpoch& seen = f.epochs.front();
      depth.segment<3>(9 + 15) = f.landmarks_n[5] - seen.state.p_n - seen.state.C_nb * seen.r_bc.back();
      EXPECT_LT(RelativeResidual(Q, depth), 1e-14);
      EXPECT_LT(MaxPrincipalAngle(depth, fast.NullBasis()), 1e-8);
      // Named as such, next to the gauge.
      const StateLayout layout{1, {0, 1, 2, 3, 4, 5}, false};
      const NullSpaceDescription d = DescribeNullSpace(GaugeDictionary(layout, f.x0, /*scale=*/true),
                                                       fast.null_space, fast.null_axes, NullSpaceColumns::Of(layout), 1e-6);
      EXPECT_EQ(d.gauges, (std::vector<std::string>{"translation_x", "translation_y", "translation_z", "yaw",
                                                    "landmark_5_depth"}));
      EXPECT_TRUE(d.unexplained.empty());
    }
  }
}

// The gauge (three translations and yaw) is null with bearings as with
// relative positions, whatever the motion and lever arms; the scale is null
// only for one camera at constant velocity and attitude.
TEST(BearingTom, ScaleIsNullOnlyForOneCameraAtConstantVelocity) {
  const struct {
    const std::vector<SpecificForceSegment>* segments;
    std::vector<Eigen::Vector3d> cameras;
    bool scale_null;
  } cases[] = {{&kConstantVelocity, {kLeft}, true},
               {&kManoeuvres, {kLeft}, false},
               {&kConstantVelocity, {kLeft, kRight}, false},
               {&kManoeuvres, {kLeft, kRight}, false}};
  for (const auto& c : cases) {
    const BearingFlight f = MakeFlight(*c.segments, c.cameras, 8, 11);
    const Eigen::MatrixXd Q = DenseBearingTom(f);
    const RankResult r = ComputeNumericalRank(Q);
    const Eigen::MatrixXd G = GaugeDirections(f);
    for (int i = 0; i < 4; ++i) EXPECT_LT(RelativeResidual(Q, G.col(i)), 1e-14) << i;
    const Eigen::VectorXd scale = ScaleDirection(f, kLeft);
    Eigen::MatrixXd expected(Q.cols(), c.scale_null ? 5 : 4);
    expected.leftCols(4) = G;
    if (c.scale_null) {
      expected.col(4) = scale;
      EXPECT_LT(RelativeResidual(Q, scale), 1e-14);
    } else {
      EXPECT_GT(RelativeResidual(Q, scale), 1e-6);
    }
    ASSERT_EQ(r.nullity(), expected.cols()) << c.cameras.size() << " cameras";
    EXPECT_LT(MaxPrincipalAngle(OrthonormalBasis(expected), r.NullBasis()), 1e-8);
  }
}

}  // namespace
}  // namespace obslam
