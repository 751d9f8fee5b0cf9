// The error-state EKF on pixel tracks (error_state_ekf.h, UpdatePixels):
// the 4 gauge directions stay unobservable for FEJ and the invariant EKF
// through pixel updates and delayed landmark initialisation, every variant
// keeps lock on stereo and monocular flights, FEJ and the invariant EKF
// consistent, the standard EKF not, and every pixel is accounted for.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/core/so3.h"
#include "obslam/core/units.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/evaluation/benchmark_flights.h"
#include "obslam/solver/ekf_run.h"
#include "ekf_gauge_passage.h"

namespace obslam {
namespace {

// The swerving flight of benchmark_flights.h, forward cameras; the first
// `seconds` of it.
Dataset SwerveDataset(bool stereo, bool exact_initial, std::uint64_t seed, double seconds = 12.0) {
  const Scenario s =
      LoadScenarioFromString(evaluation::SwervePixelScenarioYaml(stereo), "swerve.yaml").value();
  SimulationOptions sim;
  sim.exact_initial = exact_initial;
  sim.seed = seed;
  Dataset d = SimulateDataset(s, sim).value().dataset;
  const TimeNs end = d.imu.front().t_ns + FromSeconds(seconds);
  const auto late_imu = [&](const ImuSample& x) { return x.t_ns > end; };
  const auto late_pixel = [&](const PixelObservation& x) { return x.t_ns > end; };
  d.imu.erase(std::remove_if(d.imu.begin(), d.imu.end(), late_imu), d.imu.end());
  d.pixel_observations.erase(std::remove_if(d.pixel_observations.begin(), d.pixel_observations.end(), late_pixel),
                             d.pixel_observations.end());
  return d;
}

EkfOptions Variant(EkfVariant v) {
  EkfOptions o;
  o.variant = v;
  return o;
}

using testing::GaugePassage;

ErrorStateEkf::EpochStats UpdateWith(ErrorStateEkf& f, const std::vector<PixelObservation>& epoch) {
  return f.UpdatePixels(epoch);
}

GaugePassage PassGaugeVarianceThrough(const Dataset& d, const EkfOptions& options) {
  return testing::PassGaugeVarianceThrough(d, options, d.pixel_observations, UpdateWith);
}

TEST(EkfPixels, FejAndInvariantPassVarianceAlongTheGaugeThroughUnchanged) {
  // H N = 0 for the pixel Jacobian at the estimate, and a triangulated
  // landmark enters along N (dm = dp + [r x] psi: u x (p + r) = u x m), so
  // the widened prior stays widened along N(x) and the estimates agree.
  // Landmarks are kept (no window) so that P is one matrix throughout; the
  // first 5 s.
  for (const bool stereo : {true, false}) {
    const Dataset d = SwerveDataset(stereo, /*exact_initial=*/false, /*seed=*/4, /*seconds=*/5.0);
    for (EkfVariant v : {EkfVariant::kFej, EkfVariant::kInvariant}) {
      for (EkfUpdate update : {EkfUpdate::kSequential, EkfUpdate::kIterated}) {
        EkfOptions o = Variant(v);
        o.update = update;
        o.biases = BiasMode::kNone;
        const GaugePassage g = PassGaugeVarianceThrough(d, o);
        const std::string what = std::string(stereo ? "stereo " : "mono ") + ToString(v) + " " + ToString(update);
        EXPECT_GT(g.epochs, 45) << what;
        EXPECT_GT(g.landmarks_added, 20) << what;
        EXPECT_LT(g.covariance, 1e-6) << what;
        EXPECT_LT(g.position_m, 1e-6) << what;
      }
    }
    // The standard EKF learns along N.
    EkfOptions standard = Variant(EkfVariant::kStandard);
    standard.biases = BiasMode::kNone;
    EXPECT_GT(PassGaugeVarianceThrough(d, standard).covariance, 0.1) << (stereo ? "stereo" : "mono");
  }
}

// Mean over the epochs of the position NEES e^T P^-1 e (3 when consistent).
double MeanPositionNees(const Dataset& d, const EkfResult& r) {
  const GroundTruth truth = GroundTruth::FromDataset(d).value();
  double nees = 0.0;
  for (std::size_t i = 0; i < r.estimate.t_ns.size(); ++i) {
    const Eigen::Vector3d e = r.estimate.states[i].p_n - truth.At(r.estimate.t_ns[i]).p_n;
    nees += e.dot(r.estimate.covariances[i].topLeftCorner<3, 3>().ldlt().solve(e));
  }
  return nees / static_cast<double>(r.estimate.t_ns.size());
}

TEST(EkfPixels, EveryVariantKeepsLockFejAndInvariantAreConsistentTheStandardEkfIsNot) {
  // Drawn initial estimates, 1 px noise. Measured (seeds 5 and 7): mean NIS
  // 1.92-2.01; position NEES 3.3-7.0 for FEJ and invariant, 10-30 for the
  // standard EKF (its spurious yaw information); 4-dof aligned RMSE 2-5.4
  // cm against the smoother's 0.7-1.0 cm.
  for (const bool stereo : {true, false}) {
    const Dataset d = SwerveDataset(stereo, /*exact_initial=*/false, /*seed=*/5);
    double standard_nees = 0.0, consistent_nees = 1e300;
    for (EkfVariant v : {EkfVariant::kStandard, EkfVariant::kFej, EkfVariant::kInvariant}) {
      const std::string what = std::string(stereo ? "stereo " : "mono ") + ToString(v);
      const EkfResult r = RunEkf(d, Variant(v)).value();
      EXPECT_FALSE(r.lost.has_value()) << what;
      EXPECT_EQ(r.measurement_dim, 2) << what;
      // Every pixel is an update, rejected, initialising or waiting.
      EXPECT_EQ(r.updates + r.rejected + r.initialized + r.waiting, r.observations) << what;
      EXPECT_LE(r.untriangulated_pixels, r.waiting) << what;
      EXPECT_LT(r.rejected, r.observations / 1000) << what;
      EXPECT_GT(r.updates, r.observations / 2) << what;
      EXPECT_NEAR(r.nis_sum / r.updates, 2.0, 0.15) << what;
      EXPECT_LT(EvaluateAgainstTruth(d, r.estimate, /*align=*/true).rmse.value().position_m, 0.08) << what;
      EXPECT_GT(r.estimate.landmarks.size(), 200u) << what;
      const double nees = MeanPositionNees(d, r);
      if (v == EkfVariant::kStandard) {
        standard_nees = nees;
      } else {
        EXPECT_LT(nees, 9.0) << what;
        consistent_nees = std::min(consistent_nees, nees);
      }
    }
    EXPECT_GT(standard_nees, 1.5 * consistent_nees) << (stereo ? "stereo" : "mono");
  }
}

TEST(EkfPixels, TheCovarianceSimulationKeepsYawUnobservable) {
  const Dataset d = SwerveDataset(/*stereo=*/true, /*exact_initial=*/true, /*seed=*/6);
  EkfOptions o = Variant(EkfVariant::kTruth);
  o.biases = BiasMode::kNone;
  const EkfResult r = RunEkf(d, o).value();
  ASSERT_FALSE(r.estimate.covariances.empty());
  const Eigen::Matrix<double, 9, 9>& P = r.estimate.covariances.back();
  // Along the true trajectory yaw is a gauge: no pixel informs the direction
  // N_yaw = [u x p; u x v; -u; ...], only the prior, which holds it to
  // 1 / (|u x p0|^2 / s_p^2 + |u x v0|^2 / s_v^2 + 1 / s_psi^2) (here the
  // velocity prior dominates: 1 cm/s at 1.5 m/s). Tilt is observed through
  // gravity.
  const PriorSpec& prior = *d.config.prior;
  const Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
  const double gauge_yaw_std =
      1.0 / std::sqrt(u.cross(d.config.initial.p_n).squaredNorm() / prior.position_var +
                      u.cross(d.config.initial.v_n).squaredNorm() / prior.velocity_var + 1.0 / prior.attitude_var);
  EXPECT_GT(std::sqrt(P(8, 8)), 0.95 * gauge_yaw_std);
  EXPECT_LT(std::sqrt(std::max(P(6, 6), P(7, 7))), 0.5 * gauge_yaw_std);
  EXPECT_GT(r.initialized, 0);
}

TEST(EkfPixels, AMiscalibratedStereoPairIsReportedLostTheCalibratedOneIsNot) {
  // cam1 turned by 3 degrees about its optical axis in dataset.yaml only:
  // the stereo tracks are inconsistent with themselves, so most fail the
  // gate of their initialisation and the filter runs on the INS alone; that
  // must be said. (By 1 degree, 101 of 279 tracks fail and the mean NIS is
  // 4.1: warned, and not lost.)
  const Dataset d = SwerveDataset(/*stereo=*/true, /*exact_initial=*/false, /*seed=*/5);
  Dataset wrong = d;
  PinholeCamera& cam1 = wrong.config.camera.pinhole_cameras[1];
  cam1 = PinholeCamera::Create(cam1.intrinsics(), cam1.distortion(), cam1.width(), cam1.height(),
                               cam1.C_bc() * RotationFromRpy(Eigen::Vector3d(0.0, 0.0, 3.0 * kDegToRad)), cam1.r_b())
             .value();
  const EkfResult good = RunEkf(d, Variant(EkfVariant::kInvariant)).value();
  const EkfResult bad = RunEkf(wrong, Variant(EkfVariant::kInvariant)).value();
  EXPECT_FALSE(good.lost.has_value()) << good.lost->why;
  EXPECT_LT(good.tracks_rejected, good.tracks_tested / 50);
  ASSERT_TRUE(bad.lost.has_value());
  // Measured: 19 of the first 20 tests fail within 0.8 s, 247 of 282 over the flight.
  EXPECT_NE(bad.lost->why.find("pixel tracks"), std::string::npos) << bad.lost->why;
  EXPECT_GT(bad.tracks_rejected, bad.tracks_tested / 2);
  bool warned = false;
  for (const std::string& w : bad.warnings) warned |= w.find("failed its gate") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(EkfPixels, TheStartAlignmentRefusesPixelTracks) {
  const Dataset d = SwerveDataset(/*stereo=*/true, /*exact_initial=*/true, /*seed=*/6);
  EkfOptions o = Variant(EkfVariant::kStandard);
  o.alignment = StartAlignment::kOn;
  const StatusOr<EkfResult> r = RunEkf(d, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("--alignment"), std::string::npos) << r.status().message();
}

}  // namespace
}  // namespace obslam
