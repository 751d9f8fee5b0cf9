// The error-state EKF on pixel tracks (error_state_ekf.h, UpdatePixels):
// the 4 gauge directions stay unobservable for FEJ and the invariant EKF
// through pixel updates and delayed landmark initialisation, every variant
// keeps lock on stereo and monocular flights, FEJ and the invariant EKF
// consistent, the standard EKF not, every pixel is accounted for, and the
// start is aligned from stereo pairs (not from a single camera).

#include <algorithm>
#include <cmath>
#include <map>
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
#include "aligned_start_error.h"
#include "ekf_gauge_passage.h"

namespace obslam {
namespace {

// The first `seconds` of the flight of a scenario YAML.
Dataset FirstSeconds(const std::string& yaml, bool exact_initial, std::uint64_t seed, double seconds) {
  const Scenario s = LoadScenarioFromString(yaml, "swerve.yaml").value();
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

// The swerving flight of benchmark_flights.h, forward cameras; the first
// `seconds` of it.
Dataset SwerveDataset(bool stereo, bool exact_initial, std::uint64_t seed, double seconds = 12.0) {
  return FirstSeconds(evaluation::SwervePixelScenarioYaml(stereo), exact_initial, seed, seconds);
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

// The swerving flight from a prior draw of the paper's attitude prior (17
// deg per axis): the first `seconds`.
// With `biased`, the IMU has constant biases (0.05, -0.08, 0.1) m/s^2 and
// (0.5, -1, 2) deg/s and a slight random walk, so the filters estimate them
// from the default bias prior (0.5 m/s^2, 2.9 deg/s).
// `outliers`: the share of mismatched tracks (benchmark_flights.h).
Dataset SwerveFromWidePrior(bool stereo, std::uint64_t seed, double seconds, bool exact = false, bool biased = false,
                            double outliers = 0.0) {
  std::string yaml = evaluation::SwervePixelScenarioYaml(stereo, exact ? 1e-4 : 1.0, outliers);
  const auto replace = [&](const std::string& from, const std::string& to) {
    yaml.replace(yaml.find(from), from.size(), to);
  };
  replace("attitude_var: 1.0e-4", "attitude_var: 0.09");
  if (exact) replace("accel_noise: 0.01, gyro_noise_deg_s: 0.05", "accel_noise: 1.0e-7, gyro_noise_deg_s: 1.0e-6");
  if (biased) {
    replace("gyro_noise_deg_s: 0.05}",
            "gyro_noise_deg_s: 0.05, accel_bias: [0.05, -0.08, 0.1], gyro_bias_deg_s: [0.5, -1, 2], "
            "accel_bias_random_walk: 1.0e-4, gyro_bias_random_walk_deg_s: 1.0e-3}");
  }
  return FirstSeconds(yaml, /*exact_initial=*/false, seed, seconds);
}

using testing::AlignedStartError;
using testing::StartError;

TEST(EkfPixels, TheStartIsAlignedFromStereoPairsConsistentlyWithItsCovariance) {
  // 10 draws of a 17 deg attitude prior: the aligned start's tilt error and
  // its NEES in velocity and tilt (5 dof). Measured: tilt errors 0.007-0.26
  // deg after windows of 1.2-5.5 s, mean NEES 5.7 (the 95% bounds of the
  // mean of 10 chi2(5) draws are [3.2, 7.1]). The stereo points alone gave
  // 0.4-1.3 deg and 18.8, the linear bearing constraint 2-5 deg and 3,700.
  double nees_sum = 0.0;
  const int runs = 10;
  for (int seed = 1; seed <= runs; ++seed) {
    const Dataset d = SwerveFromWidePrior(/*stereo=*/true, static_cast<std::uint64_t>(seed), 6.0);
    EkfOptions o;
    o.alignment = StartAlignment::kOn;
    const EkfResult r = RunEkf(d, o).value();
    ASSERT_TRUE(r.alignment.has_value()) << seed;
    EXPECT_GT(r.alignment->observations, 0) << seed;
    EXPECT_LE(r.alignment->tilt_sigma_deg, 1.0) << seed;
    const StartError e = AlignedStartError(d, r);
    EXPECT_LT(e.tilt_deg, 1.0) << seed;
    nees_sum += e.nees;
  }
  EXPECT_GT(nees_sum / runs, 2.5);
  EXPECT_LT(nees_sum / runs, 10.0);
}

TEST(EkfPixels, TheAlignmentLeavesMismatchedTracksOut) {
  // The same draws with and without 10% mismatched tracks (the simulator
  // displaces some tracks, the rest and the noise stay the same): the
  // mismatches are left out and counted, and the start stays where the
  // clean tracks put it, to within twice its sigma. Measured: 18 tracks left
  // out over 5 draws, starts 0.002-0.38 deg apart at sigmas of 0.03-0.37;
  // without Huber's weights the alignment failed on the first draw.
  int left_out = 0, left_out_clean = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    EkfOptions o;
    o.alignment = StartAlignment::kOn;
    const Dataset clean = SwerveFromWidePrior(/*stereo=*/true, seed, 6.0);
    const Dataset mixed = SwerveFromWidePrior(/*stereo=*/true, seed, 6.0, false, false, /*outliers=*/0.1);
    const EkfResult c = RunEkf(clean, o).value(), m = RunEkf(mixed, o).value();
    ASSERT_TRUE(c.alignment && m.alignment) << seed;
    left_out += m.alignment->mismatched_tracks;
    left_out_clean += c.alignment->mismatched_tracks;
    const NavState& x_clean = c.estimate.states.front();
    const NavState& x_mixed = m.estimate.states.front();
    const Eigen::Vector3d psi = -Log(x_clean.C_nb * x_mixed.C_nb.transpose());
    EXPECT_LT(psi.head<2>().norm() * kRadToDeg, 2.0 * m.alignment->tilt_sigma_deg + 0.05) << seed;
  }
  EXPECT_GT(left_out, 0);
  EXPECT_LE(left_out_clean, 1);  // 0.1% of clean tracks fail the test
}

TEST(EkfPixels, TheWindowsPixelsOfTracksTheStartLeavesOutAreCountedApart) {
  // A track with a single pixel in the window (it begins at the window's
  // last epoch, in one camera) has no ray to triangulate with there, and a
  // far one too little parallax: the start leaves them out, and their window
  // pixels, in neither the start nor an update, are counted apart and
  // warned of. Every pixel is counted once.
  int single_pixel_tracks = 0, left_out = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Dataset d = SwerveFromWidePrior(/*stereo=*/true, seed, 6.0);
    EkfOptions o;
    o.alignment = StartAlignment::kOn;
    const EkfResult r = RunEkf(d, o).value();
    ASSERT_TRUE(r.alignment.has_value()) << seed;
    const TimeNs window_end = d.imu.front().t_ns + FromSeconds(r.alignment->window_s) + 1000;
    std::map<int, int> in_window;  // track -> pixels
    int pixels = 0;
    for (const PixelObservation& p : d.pixel_observations) {
      if (p.t_ns > window_end) continue;
      ++in_window[p.track_id];
      ++pixels;
    }
    int single = 0;
    for (const auto& [track, n] : in_window) single += n == 1 ? 1 : 0;
    single_pixel_tracks += single;
    left_out += r.alignment->left_out;
    EXPECT_EQ(r.alignment->observations + r.alignment->left_out, pixels) << seed;
    EXPECT_GE(r.alignment->untriangulated_tracks, single) << seed;
    EXPECT_GE(r.alignment->left_out, single) << seed;
    EXPECT_LT(r.alignment->left_out, pixels / 4) << seed;  // most are in the start
    EXPECT_EQ(r.alignment->observations + r.alignment->left_out + r.observations + r.skipped + r.dropped,
              static_cast<int>(d.pixel_observations.size()))
        << seed;
    const bool warned = std::any_of(r.warnings.begin(), r.warnings.end(), [](const std::string& w) {
      return w.find("pixels of the alignment's window are in neither the start nor an update") != std::string::npos;
    });
    EXPECT_EQ(warned, r.alignment->left_out > 0) << seed;
  }
  EXPECT_GT(single_pixel_tracks, 0);
  EXPECT_GT(left_out, single_pixel_tracks);
}

TEST(EkfPixels, WithBiasesEstimatedTheAlignedStartIsConsistentAndStartsTheBiasesAtItsEstimate) {
  // The alignment estimates the biases' corrections over its window with
  // the filter's bias prior (and |b| = g), integrating the deltas again at
  // each iterate's biases. Measured over 10 draws of biases (0.05, -0.08,
  // 0.1) m/s^2, (0.5, -1, 2) deg/s: tilt errors 0.4-1.5 deg, mean NEES 5.4,
  // the gyro bias to 0.04 deg/s. With the deltas' first-order bias
  // correction about the initial (zero) biases instead: 0.35-5.5 deg and
  // 103; with the biases taken at zero without their uncertainty, 9,400.
  double nees_sum = 0.0;
  const int runs = 10;
  const Eigen::Vector3d true_gyro_bias = Eigen::Vector3d(0.5, -1.0, 2.0) * kDegToRad;
  for (int seed = 1; seed <= runs; ++seed) {
    const Dataset d = SwerveFromWidePrior(/*stereo=*/true, static_cast<std::uint64_t>(seed), 6.0, /*exact=*/false,
                                          /*biased=*/true);
    EkfOptions o;
    o.alignment = StartAlignment::kOn;
    const EkfResult r = RunEkf(d, o).value();
    ASSERT_EQ(r.options.biases, BiasMode::kRandomWalk);
    ASSERT_TRUE(r.alignment.has_value()) << seed;
    const StartError e = AlignedStartError(d, r);
    EXPECT_LT(e.tilt_deg, 2.5) << seed;
    nees_sum += e.nees;
    // The filter's biases start at the alignment's estimate, not at zero,
    // with its sigma (measured 0.01-0.06 deg/s, errors within 1.9 sigma).
    const Eigen::Vector3d gyro_sigma = r.estimate.bias_covariances.front().diagonal().tail<3>().cwiseSqrt();
    EXPECT_LT(gyro_sigma.maxCoeff(), 0.1 * kDegToRad) << seed;
    EXPECT_LT((r.estimate.biases.front().gyro - true_gyro_bias).cwiseAbs().cwiseQuotient(gyro_sigma).maxCoeff(), 3.0)
        << seed;
  }
  EXPECT_GT(nees_sum / runs, 2.5);
  EXPECT_LT(nees_sum / runs, 10.0);
}

TEST(EkfPixels, TheStartsJointCovarianceWithTheBiasesCarriesTheFilter) {
  // The same biased flight over 12 s: the filter starts from the joint
  // covariance of the start and the biases (the accelerometer bias and the
  // tilt trade off over the window). Measured (4-dof position RMSE, 10
  // draws): median 0.10 m (0.06-0.21); without the cross terms between
  // the biases and the rest, 0.14 m (0.06-0.20); from the start's 9 x 9
  // marginal, the biases at their prior, 0.38 m (0.15-1.95). Over these 4
  // draws: 0.07-0.14 m, against 0.17-1.56 m from the 9 x 9 marginal.
  double rmse_sum = 0.0;
  const int runs = 4;
  for (std::uint64_t seed = 1; seed <= runs; ++seed) {
    const Dataset d = SwerveFromWidePrior(/*stereo=*/true, seed, 12.0, /*exact=*/false, /*biased=*/true);
    EkfOptions o;
    o.alignment = StartAlignment::kOn;
    const EkfResult r = RunEkf(d, o).value();
    EXPECT_FALSE(r.lost.has_value()) << seed;
    rmse_sum += EvaluateAgainstTruth(d, r.estimate, /*align=*/true).rmse.value().position_m;
  }
  EXPECT_LT(rmse_sum / runs, 0.2);
}

TEST(EkfPixels, ExactStereoPairsAlignTheStartToTheirSigma) {
  // Pixel noise 1e-4 px, IMU noise 1e-7: the tilt to its (tiny) sigma.
  // Measured 0.0027 deg against 0.0020.
  const Dataset d = SwerveFromWidePrior(/*stereo=*/true, /*seed=*/3, 6.0, /*exact=*/true);
  EkfOptions o;
  o.alignment = StartAlignment::kOn;
  const EkfResult r = RunEkf(d, o).value();
  ASSERT_TRUE(r.alignment.has_value());
  EXPECT_LT(r.alignment->tilt_sigma_deg, 0.05);
  EXPECT_LT(AlignedStartError(d, r).tilt_deg, 3.0 * r.alignment->tilt_sigma_deg);
}

TEST(EkfPixels, AlignedOnStereoPairsTheFilterKeepsAWideAttitudePriorUnalignedItDoesNot) {
  // The standard EKF from 17 deg draws over 12 s, aligned or not. Measured
  // (4-dof aligned position RMSE): aligned 0.04-0.09 m, never lost;
  // unaligned lost in 2 of the 4 (109 and 3.2 m), 0.14-0.52 m otherwise.
  // A single camera cannot be aligned (its tracks are not stereo pairs):
  // the filter says so and starts from the prior.
  EkfOptions aligned, off;
  aligned.alignment = StartAlignment::kOn;
  off.alignment = StartAlignment::kOff;
  int lost_unaligned = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Dataset d = SwerveFromWidePrior(/*stereo=*/true, seed, 12.0);
    const EkfResult a = RunEkf(d, aligned).value(), u = RunEkf(d, off).value();
    const double rmse_aligned = EvaluateAgainstTruth(d, a.estimate, /*align=*/true).rmse.value().position_m;
    EXPECT_FALSE(a.lost.has_value()) << seed;
    EXPECT_LT(rmse_aligned, 0.3) << seed;
    lost_unaligned += u.lost.has_value() ? 1 : 0;
  }
  EXPECT_GE(lost_unaligned, 1);

  const Dataset mono = SwerveFromWidePrior(/*stereo=*/false, /*seed=*/2, 6.0);
  const EkfResult m = RunEkf(mono, aligned).value();
  EXPECT_FALSE(m.alignment.has_value());
  bool warned = false;
  for (const std::string& w : m.warnings) warned |= w.find("two cameras at once") != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace obslam
