// The error-state EKF on the paper's Section-6 flight: covariance hygiene,
// the yaw gauge (kept by the covariance simulation, FEJ and the invariant
// EKF, lost by the standard EKF and by frozen geometry), the NIS gate, the
// paper's augmented landmark prior, and agreement with the batch smoother.

#include <cmath>
#include <optional>
#include <set>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "obslam/core/trajectory_evaluation.h"
#include "obslam/solver/ekf_run.h"
#include "obslam/solver/refine.h"
#include "ekf_gauge_passage.h"
#include "paper_flights.h"
#include "test_utils.h"

namespace obslam {
namespace {

using testing::ExactPaperFlight;
using testing::GaugePassage;
using testing::PaperFlight;

double YawStd(const EkfResult& r) { return std::sqrt(r.estimate.covariances.back()(8, 8)); }
double PriorYawStd(const Dataset& d) { return std::sqrt(d.config.prior->attitude_var); }

// The filters from dataset.yaml's estimate: the start alignment (ekf_run_test.cc)
// would take the first seconds' observations out of the updates.
EkfOptions Variant(EkfVariant v) {
  EkfOptions o;
  o.variant = v;
  o.alignment = StartAlignment::kOff;
  return o;
}

TEST(ErrorStateEkf, CovarianceStaysSymmetricPositiveDefinite) {
  const Dataset d = PaperFlight(/*exact_initial=*/true);
  int epoch = 0, checked = 0;
  const EkfResult r = RunEkf(d, Variant(EkfVariant::kStandard), [&](const ErrorStateEkf& ekf) {
                        if (epoch++ % 97 != 0) return;
                        const Eigen::MatrixXd& P = ekf.covariance();
                        ASSERT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0);
                        const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues();
                        EXPECT_GT(eig.minCoeff(), 0.0) << "epoch " << epoch;
                        ++checked;
                      }).value();
  EXPECT_GT(checked, 20);
  EXPECT_EQ(r.updates + r.initialized, r.observations);
  // Noisy readings, exact start: the innovations are consistent.
  EXPECT_NEAR(r.nis_sum / r.updates, 3.0, 0.15);
}

// Propagation leaves the vehicle/landmark cross-covariance to the next read
// (the product of the transitions applied at once): a filter read after every
// IMU sample and one read after 2 s of them hold the same covariance.
TEST(ErrorStateEkf, TheLazyCrossCovarianceIsThatOfPropagatingItEverySample) {
  const Dataset d = PaperFlight(/*exact_initial=*/false);
  for (const BiasMode biases : {BiasMode::kNone, BiasMode::kRandomWalk}) {
    EkfOptions options = Variant(EkfVariant::kInvariant);
    options.biases = biases;
    const PriorSpec& prior = *d.config.prior;
    Eigen::Matrix<double, 9, 9> P0 = Eigen::Matrix<double, 9, 9>::Zero();
    P0.diagonal() << Eigen::Vector3d::Constant(prior.position_var), Eigen::Vector3d::Constant(prior.velocity_var),
        Eigen::Vector3d::Constant(prior.attitude_var);
    const TimeNs t0 = d.imu.front().t_ns;
    ErrorStateEkf eager(d.config, options, t0, d.config.initial, P0);
    ErrorStateEkf lazy(d.config, options, t0, d.config.initial, P0);
    // Landmarks into the state: the observations of the first epochs.
    std::vector<Observation> first;
    for (const Observation& o : d.observations) {
      if (o.t_ns == d.observations.front().t_ns) first.push_back(o);
    }
    std::size_t k = 0;
    const auto propagate_to = [&](ErrorStateEkf* ekf, TimeNs until, bool read) {
      for (std::size_t i = k; i + 1 < d.imu.size() && ekf->t() < until; ++i) {
        const TimeNs next = std::min(until, d.imu[i + 1].t_ns);
        if (next > ekf->t()) ekf->Propagate(d.imu[i], ToSeconds(next - ekf->t()));
        if (read) ekf->covariance();
      }
    };
    propagate_to(&eager, first.front().t_ns, true);
    propagate_to(&lazy, first.front().t_ns, false);
    eager.Update(first);
    lazy.Update(first);
    ASSERT_GT(lazy.num_landmarks(), 0);
    while (k + 1 < d.imu.size() && d.imu[k + 1].t_ns <= first.front().t_ns) ++k;
    const TimeNs end = first.front().t_ns + FromSeconds(2.0);
    propagate_to(&eager, end, true);
    propagate_to(&lazy, end, false);
    const Eigen::MatrixXd& P = eager.covariance();
    ASSERT_EQ(lazy.covariance().rows(), P.rows());
    EXPECT_LT((lazy.covariance() - P).cwiseAbs().maxCoeff(), 1e-12 * P.cwiseAbs().maxCoeff()) << ToString(biases);
    EXPECT_GT(P.topRightCorner(lazy.vehicle_dim(), P.cols() - lazy.vehicle_dim()).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(ErrorStateEkf, CovarianceSimulationKeepsYawUnobservableFrozenGeometryDoesNot) {
  const Dataset d = PaperFlight(/*exact_initial=*/true);
  const EkfResult tv = RunEkf(d, Variant(EkfVariant::kTruth)).value();
  EkfOptions frozen = Variant(EkfVariant::kTruth);
  frozen.frozen_geometry_s = 50.0;  // the paper's PWCS segments
  const EkfResult pwcs = RunEkf(d, frozen).value();
  // Along the true r(t) yaw is a gauge: only the prior holds it (the prior on
  // p, v leaks a little into N_yaw = [u x p; u x v; -u; u x m]).
  EXPECT_GT(YawStd(tv), 0.95 * PriorYawStd(d));
  EXPECT_LE(YawStd(tv), PriorYawStd(d));
  // Frozen r gives the spurious yaw information of the PWCS analysis.
  EXPECT_LT(YawStd(pwcs), 0.5 * PriorYawStd(d));
}

TEST(ErrorStateEkf, FejAndInvariantKeepTheYawGaugeTheStandardEkfLosesIt) {
  const Dataset d = PaperFlight(/*exact_initial=*/true);
  const EkfResult standard = RunEkf(d, Variant(EkfVariant::kStandard)).value();
  EXPECT_LT(YawStd(standard), 0.1 * PriorYawStd(d));
  // Their vehicle covariance is the smoother's last marginal to the
  // difference their linearisation points make (measured up to 5%); the
  // standard EKF's position sigma is less than half of it.
  RefineOptions options;
  options.smoother.progress = false;
  const RefineResult batch = Refine(d, options).value();
  ASSERT_TRUE(batch.covariances.has_value());
  const auto& Pb = batch.covariances->states.back();
  EXPECT_LT(std::sqrt(standard.estimate.covariances.back()(0, 0) / Pb(0, 0)), 0.5);
  for (EkfVariant v : {EkfVariant::kFej, EkfVariant::kInvariant}) {
    const EkfResult r = RunEkf(d, Variant(v)).value();
    EXPECT_GT(YawStd(r), 0.95 * PriorYawStd(d)) << ToString(v);
    for (int i = 0; i < 9; ++i) {
      EXPECT_NEAR(std::sqrt(r.estimate.covariances.back()(i, i) / Pb(i, i)), 1.0, 0.1) << ToString(v) << " " << i;
    }
    EXPECT_NEAR(r.nis_sum / r.updates, 3.0, 0.15) << ToString(v);
    // The bearing of a landmark almost below is far from linear; the
    // iterated update, which relinearises there, measured 0.21 m/s (the
    // one-shot update 0.15).
    EXPECT_LT(EvaluateAgainstTruth(d, r.estimate, /*align=*/false).rmse.value().velocity_mps, 0.3) << ToString(v);
  }
}

// The filter's updates of one epoch of 3-vector observations.
ErrorStateEkf::EpochStats UpdateWith(ErrorStateEkf& f, const std::vector<Observation>& epoch) { return f.Update(epoch); }

GaugePassage PassGaugeVarianceThrough(const Dataset& d, const EkfOptions& options) {
  return testing::PassGaugeVarianceThrough(d, options, d.observations, UpdateWith);
}

TEST(ErrorStateEkf, FejAndInvariantPassVarianceAlongTheGaugeThroughUnchanged) {
  // No information along N: a prior widened along N0 stays widened along
  // N(x) by exactly as much, and the estimates do not change (P H^T is the
  // same since H N = 0). A drawn initial estimate (1.8 deg per axis), so
  // the corrections are large. Two landmarks, each update type, biases or
  // none.
  Scenario s = LoadScenario("paper-section-6").value();
  s.prior->attitude_var = 1e-3;
  SimulationOptions so;
  so.seed = 3;
  const Dataset d = SimulateDataset(s, so).value().dataset;
  for (EkfVariant v : {EkfVariant::kFej, EkfVariant::kInvariant}) {
    for (EkfUpdate update : {EkfUpdate::kSequential, EkfUpdate::kIterated}) {
      for (BiasMode biases : {BiasMode::kNone, BiasMode::kConstant}) {
        EkfOptions o = Variant(v);
        o.update = update;
        o.biases = biases;
        const GaugePassage g = PassGaugeVarianceThrough(d, o);
        const std::string what = ToString(v) + " " + ToString(update) + " " + ToString(biases);
        EXPECT_GT(g.epochs, 2000) << what;
        EXPECT_LT(g.covariance, 1e-6) << what;
        EXPECT_LT(g.position_m, 1e-6) << what;
      }
    }
  }
  // The standard EKF learns along N: the extra variance shrinks.
  const GaugePassage standard = PassGaugeVarianceThrough(d, Variant(EkfVariant::kStandard));
  EXPECT_GT(standard.covariance, 0.1);
}

TEST(ErrorStateEkf, InvariantConvergesFromADrawOfThePapersAttitudePrior) {
  // The initial estimate drawn from the paper's P0 (17 deg per axis).
  const Dataset d = PaperFlight(/*exact_initial=*/false, /*seed=*/1);
  for (EkfUpdate update : {EkfUpdate::kStacked, EkfUpdate::kIterated}) {
    EkfOptions o = Variant(EkfVariant::kInvariant);
    o.update = update;
    const EkfResult r = RunEkf(d, o).value();
    // The gate at 0.9999 rejects 0.4 of 3750 consistent observations on average.
    EXPECT_LE(r.rejected, 3) << ToString(update);
    // Measured 3.09 (stacked) and 3.21 (iterated): the nadir bearing's
    // nonlinearity, not a lost filter (that is a mean NIS of 1e2 and more).
    EXPECT_NEAR(r.nis_sum / r.updates, 3.0, 0.3) << ToString(update);
    EXPECT_LT(EvaluateAgainstTruth(d, r.estimate, /*align=*/false).rmse.value().position_m, 10.0) << ToString(update);
    EXPECT_GT(YawStd(r), 0.85 * PriorYawStd(d)) << ToString(update);
  }
}

TEST(ErrorStateEkf, AStackedUpdateEqualsTheSequentialOneForOneObservation) {
  // One observation per epoch after the first (feature 1 only in the first
  // 50 s): the stacked and the sequential update are the same filter.
  const Dataset d = PaperFlight(/*exact_initial=*/true);
  EkfOptions sequential = Variant(EkfVariant::kStandard), stacked = sequential;
  sequential.update = EkfUpdate::kSequential;
  stacked.update = EkfUpdate::kStacked;
  const EkfResult a = RunEkf(d, sequential).value();
  const EkfResult b = RunEkf(d, stacked).value();
  ASSERT_EQ(a.estimate.t_ns.size(), b.estimate.t_ns.size());
  const std::size_t k = a.estimate.t_ns.size() / 3;  // t = 33 s, one landmark in view
  EXPECT_LT((a.estimate.states[k].p_n - b.estimate.states[k].p_n).norm(), 1e-9);
  EXPECT_TRUE(testing::MatricesNear(a.estimate.covariances[k], b.estimate.covariances[k], 1e-9));
}

TEST(ErrorStateEkf, NisGateRejectsAnOutlierAndNothingElse) {
  const Dataset clean = PaperFlight(/*exact_initial=*/true);
  Dataset corrupted = clean;
  Dataset removed = clean;
  const std::size_t k = clean.observations.size() / 2;
  corrupted.observations[k].z[0] += 200.0;  // range +40 sigma
  removed.observations.erase(removed.observations.begin() + static_cast<long>(k));
  const EkfOptions gated = Variant(EkfVariant::kStandard);
  const EkfResult base = RunEkf(clean, gated).value();
  const EkfResult with = RunEkf(corrupted, gated).value();
  const EkfResult without = RunEkf(removed, gated).value();
  EXPECT_EQ(with.rejected, base.rejected + 1);
  // A rejected observation changes nothing: the run equals the one without it.
  EXPECT_LT((with.estimate.states.back().p_n - without.estimate.states.back().p_n).norm(), 1e-9);
  EkfOptions open = gated;
  open.nis_gate_probability = 0.0;
  const EkfResult ungated = RunEkf(corrupted, open).value();
  EXPECT_EQ(ungated.rejected, 0);
  EXPECT_FALSE(std::isfinite(ungated.gate));
  EXPECT_GT((ungated.estimate.states.back().p_n - without.estimate.states.back().p_n).norm(), 1e-3);
}

TEST(ErrorStateEkf, AugmentedPriorApproachesFirstObservationInitialisation) {
  // The paper's eq. 17 (U_m = 1e9 m^2, then an update) is the first-observation
  // initialisation in the limit U_m -> infinity.
  const Dataset d = PaperFlight(/*exact_initial=*/true);
  const EkfResult first = RunEkf(d, Variant(EkfVariant::kTruth)).value();
  EkfOptions augmented = Variant(EkfVariant::kTruth);
  augmented.landmark_initialization = LandmarkInitialization::kAugmentedPrior;
  const EkfResult aug = RunEkf(d, augmented).value();
  ASSERT_EQ(aug.estimate.covariances.size(), first.estimate.covariances.size());
  const auto& Pa = aug.estimate.covariances.back();
  const auto& Pf = first.estimate.covariances.back();
  EXPECT_LT((Pa - Pf).norm(), 1e-4 * Pf.norm());
  EXPECT_LT((aug.estimate.landmark_covariances[0] - first.estimate.landmark_covariances[0]).norm(),
            1e-4 * first.estimate.landmark_covariances[0].norm());
}

TEST(ErrorStateEkf, AtTheTruthEveryVariantEqualsTheSmoothersLastMarginal) {
  // At the last epoch the filter's posterior is the smoother's marginal (both
  // condition on all the data) when both linearise at the same point.
  const Dataset d = ExactPaperFlight();
  RefineOptions options;
  options.smoother.progress = false;
  const RefineResult batch = Refine(d, options).value();
  ASSERT_TRUE(batch.covariances.has_value());
  const auto& Pb = batch.covariances->states.back();
  for (EkfVariant v : {EkfVariant::kTruth, EkfVariant::kStandard, EkfVariant::kFej, EkfVariant::kInvariant}) {
    const EkfResult r = RunEkf(d, Variant(v)).value();
    const auto& Pe = r.estimate.covariances.back();
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(std::sqrt(Pe(i, i) / Pb(i, i)), 1.0, 1e-3) << ToString(v) << " state " << i;
  }
}

TEST(ErrorStateEkf, MarginalizingALandmarkKeepsTheOthersJointCovariance) {
  const Dataset d = PaperFlight(/*exact_initial=*/true);
  std::optional<ErrorStateEkf> last;
  RunEkf(d, Variant(EkfVariant::kStandard), [&](const ErrorStateEkf& ekf) { last.emplace(ekf); }).value();
  ASSERT_TRUE(last.has_value());
  ASSERT_EQ(last->num_landmarks(), 2);
  const Eigen::MatrixXd P = last->covariance();
  const int id0 = last->landmark_id(0), id1 = last->landmark_id(1);
  const Eigen::Matrix3d first_landmark = P.block<3, 3>(9, 9);
  const std::vector<ErrorStateEkf::RetiredLandmark> retired = last->Marginalize({0});
  ASSERT_EQ(retired.size(), 1u);
  const ErrorStateEkf::RetiredLandmark& gone = retired.front();
  EXPECT_EQ(gone.id, id0);
  EXPECT_TRUE(gone.covariance == first_landmark);
  EXPECT_EQ(last->SlotOf(id0), -1);
  EXPECT_EQ(last->SlotOf(id1), 0);
  // The marginal of a Gaussian: the other rows and columns, unchanged.
  Eigen::MatrixXd expected(12, 12);
  expected << P.block<9, 9>(0, 0), P.block<9, 3>(0, 12), P.block<3, 9>(12, 0), P.block<3, 3>(12, 12);
  EXPECT_TRUE(last->covariance() == expected);
  // With every other observation of one landmark removed, a window shorter
  // than the gap marginalises it between its sightings and re-enters it at
  // each; the output keeps one estimate per id.
  Dataset gappy = d;
  gappy.observations.clear();
  int sightings = 0;
  for (const Observation& o : d.observations) {
    if (o.landmark_id == id1 && sightings++ % 2 == 1) continue;
    gappy.observations.push_back(o);
  }
  // A window shorter than the camera period marginalises a landmark at every
  // epoch that does not see it, so it enters at each sighting that the
  // previous epoch did not have.
  int entries = 0;
  std::set<int> previous_epoch, this_epoch;
  TimeNs epoch = -1;
  for (const Observation& o : gappy.observations) {
    if (o.t_ns != epoch) {
      previous_epoch.swap(this_epoch);
      this_epoch.clear();
      epoch = o.t_ns;
    }
    this_epoch.insert(o.landmark_id);
    if (previous_epoch.count(o.landmark_id) == 0) ++entries;
  }
  ASSERT_GT(entries, sightings / 4);  // the thinning made gaps
  EkfOptions windowed = Variant(EkfVariant::kStandard);
  windowed.landmark_window_s = 0.01;
  const EkfResult r = RunEkf(gappy, windowed).value();
  EXPECT_EQ(r.estimate.landmarks.size(), 2u);
  EXPECT_EQ(r.initialized, entries);
  windowed.landmark_window_s = 1.0;
  EXPECT_EQ(RunEkf(gappy, windowed).value().initialized, 2);
}

TEST(ErrorStateEkf, RejectsDatasetsItCannotRun) {
  Dataset d = PaperFlight(/*exact_initial=*/true);
  Dataset no_truth = d;
  no_truth.groundtruth.reset();
  no_truth.groundtruth_states.reset();
  EXPECT_FALSE(RunEkf(no_truth, Variant(EkfVariant::kTruth)).ok());
  EXPECT_TRUE(RunEkf(no_truth, Variant(EkfVariant::kStandard)).ok());
  EkfOptions frozen = Variant(EkfVariant::kStandard);
  frozen.frozen_geometry_s = 10.0;
  EXPECT_FALSE(RunEkf(d, frozen).ok());
  d.config.prior.reset();
  const auto no_prior = RunEkf(d, Variant(EkfVariant::kStandard));
  ASSERT_FALSE(no_prior.ok());
  EXPECT_NE(no_prior.status().message().find("prior"), std::string::npos);
}

}  // namespace
}  // namespace obslam
