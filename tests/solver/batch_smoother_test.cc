#include "obslam/solver/batch_smoother.h"

#include <random>

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/simulation.h"
#include "obslam/core/so3.h"
#include "obslam/solver/nav_state_manifold.h"
#include "test_utils.h"

namespace obslam {
namespace {

// A dataset with exact readings, but the noise model of the scenario (the
// paper's Table 2) in dataset.yaml to weigh the factors.
SimulatedDataset ExactDataset(const std::string& scenario_name) {
  Scenario s = LoadScenario(scenario_name).value();
  const Scenario noisy = s;
  s.imu.accel_noise = s.imu.gyro_noise = 0.0;
  s.camera.position_noise = s.camera.range_noise = s.camera.bearing_noise_rad = s.camera.elevation_noise_rad = 0.0;
  SimulationOptions options;
  options.exact_initial = true;
  SimulatedDataset sim = SimulateDataset(s, options).value();
  sim.dataset.config.imu = noisy.imu;
  sim.dataset.config.camera = noisy.camera;
  return sim;
}

// Moves every free block away from the truth.
void Perturb(SmootherProblem* p, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const NavStateManifold nav;
  for (int k = 1; k < p->num_keyframes(); ++k) {
    double d[9];
    for (int i = 0; i < 9; ++i) d[i] = (i < 3 ? 0.5 : i < 6 ? 0.05 : 0.01) * g(rng);
    double moved[10];
    nav.Plus(p->state_block(k), d, moved);
    std::copy(moved, moved + 10, p->state_block(k));
  }
  for (int l = 0; l < p->num_landmarks(); ++l) {
    for (int i = 0; i < 3; ++i) p->landmark_block(l)[i] += 3.0 * g(rng);
  }
}

struct Errors {
  double position = 0, velocity = 0, attitude = 0, landmark = 0;
};

Errors MaxErrors(const SmootherProblem& p, const SimulatedDataset& sim) {
  Errors e;
  std::size_t j = 0;
  for (int k = 0; k < p.num_keyframes(); ++k) {
    while (sim.truth[j].t_ns < p.keyframe_time(k)) ++j;
    const GroundTruthState& t = sim.truth[j];
    const NavState x = p.State(k);
    e.position = std::max(e.position, (x.p_n - t.p_n).norm());
    e.velocity = std::max(e.velocity, (x.v_n - t.v_n).norm());
    e.attitude = std::max(e.attitude, Log(x.C_nb.transpose() * t.q_nb.toRotationMatrix()).norm());
  }
  for (int l = 0; l < p.num_landmarks(); ++l) {
    for (const LandmarkSpec& lm : *sim.dataset.landmarks) {
      if (lm.id == p.landmark_id(l)) e.landmark = std::max(e.landmark, (p.Landmark(l) - lm.m_n).norm());
    }
  }
  return e;
}

TEST(BatchSmoother, NoiseFreeDataGiveTheTruth) {
  for (const char* name : {"paper-section-6", "paper-case-2"}) {
    for (LinearSolver solver : {LinearSolver::kAuto, LinearSolver::kSparseNormalCholesky}) {
      const SimulatedDataset sim = ExactDataset(name);
      SmootherOptions options;
      options.progress = false;
      options.linear_solver = solver;
      std::unique_ptr<SmootherProblem> p = SmootherProblem::Build(sim.dataset, options).value();
      EXPECT_EQ(p->num_keyframes(), 2500);
      Perturb(p.get(), 1);
      const SolveReport r = Solve(options, p.get());
      EXPECT_TRUE(r.converged) << name << ": " << r.termination;
      const Errors e = MaxErrors(*p, sim);
      EXPECT_LT(e.position, 1e-6) << name << " " << ToString(solver);
      EXPECT_LT(e.velocity, 1e-7) << name;
      EXPECT_LT(e.attitude, 1e-8) << name;
      EXPECT_LT(e.landmark, 1e-6) << name;
      EXPECT_LT(r.final_cost, 1e-12) << name;
    }
  }
}

TEST(BatchSmoother, FixedGaugeHoldsTheFirstPositionAndYaw) {
  const SimulatedDataset sim = ExactDataset("paper-case-2");
  SmootherOptions options;
  options.progress = false;
  options.gauge = GaugeMode::kFixed;
  std::unique_ptr<SmootherProblem> p = SmootherProblem::Build(sim.dataset, options).value();
  Perturb(p.get(), 2);
  const NavState first = p->State(0);
  ASSERT_TRUE(Solve(options, p.get()).converged);
  EXPECT_EQ(p->State(0).p_n, first.p_n);
  // Solver tolerance: 1e-4 of the camera's 0.1 m sigma.
  const Errors e = MaxErrors(*p, sim);
  EXPECT_LT(e.position, 1e-5);
  EXPECT_LT(e.attitude, 1e-7);
}

TEST(BatchSmoother, FilterAndWindowInitialisationReachTheSameOptimum) {
  // The paper's flight from a draw of its 17-degree attitude prior: the
  // invariant EKF's forward pass and the aligned growing windows both bring
  // the solve to the same minimum; the filter with fewer iterations.
  Scenario s = LoadScenario("paper-section-6").value();
  SimulationOptions sim_options;
  sim_options.seed = 1;
  const Dataset d = SimulateDataset(s, sim_options).value().dataset;
  SmootherOptions filter;
  filter.progress = false;
  SmootherOptions windows = filter;
  windows.initialization = SmootherInitialization::kWindows;
  auto a = SmootherProblem::Build(d, filter).value();
  auto b = SmootherProblem::Build(d, windows).value();
  const SolveReport ra = Solve(filter, a.get());
  const SolveReport rb = Solve(windows, b.get());
  ASSERT_TRUE(ra.converged && rb.converged);
  EXPECT_EQ(ra.initialization, SmootherInitialization::kFilter);
  EXPECT_EQ(rb.initialization, SmootherInitialization::kWindows);
  EXPECT_NEAR(ra.final_cost, rb.final_cost, 1e-6 * rb.final_cost);
  EXPECT_LT(ra.iterations + ra.initialization_iterations, rb.iterations + rb.initialization_iterations);
  for (int k = 0; k < a->num_keyframes(); k += 250) {
    EXPECT_LT((a->State(k).p_n - b->State(k).p_n).norm(), 1e-2) << k;  // the stopping rule; sigma_p >= 1 m
  }
  // With a constant bias to estimate the filter initialises it too (the
  // windows did not converge here). The flight's biases are zero, so the
  // larger model, whose b = 0 costs nothing more, ends at most a hair lower.
  SmootherOptions with_biases = filter;
  with_biases.biases = BiasMode::kConstant;
  auto c = SmootherProblem::Build(d, with_biases).value();
  const SolveReport rc = Solve(with_biases, c.get());
  ASSERT_TRUE(rc.converged) << rc.termination;
  EXPECT_EQ(rc.initialization, SmootherInitialization::kFilter);
  EXPECT_LE(rc.final_cost, ra.final_cost * (1.0 + 1e-6));
  EXPECT_GT(rc.final_cost, 0.99 * ra.final_cost);
}

// Paper case 2 from a draw of its prior (seed), refined with a constant bias.
SolveReport SolveWithConstantBias(std::uint64_t seed, std::unique_ptr<SmootherProblem>* p) {
  SimulationOptions sim_options;
  sim_options.seed = seed;
  const Dataset d = SimulateDataset(LoadScenario("paper-case-2").value(), sim_options).value().dataset;
  SmootherOptions o;
  o.progress = false;
  o.biases = BiasMode::kConstant;
  *p = SmootherProblem::Build(d, o).value();
  return Solve(o, p->get());
}

TEST(BatchSmoother, FromPriorDrawsAtConstantAttitudeTheAlignedFilterStartConvergesQuickly) {
  // Paper case 2 from draws of its prior (17 degrees of attitude sigma), a
  // constant bias estimated: at constant attitude the tilt/accelerometer-bias
  // pairs are unobservable. A filter started at the draw splits the gravity
  // error between tilt and bias (seed 2: both EKFs with bias states lost the
  // flight, and from the bias-free pass the solve took 56 iterations along
  // that valley); started with the tilt aligned with gravity, the bias at its
  // prior mean, it keeps the flight and the solve converges at once
  // (measured: 7 iterations for seeds 1 and 2).
  for (std::uint64_t seed : {1, 2, 3}) {
    std::unique_ptr<SmootherProblem> p;
    const SolveReport r = SolveWithConstantBias(seed, &p);
    ASSERT_TRUE(r.converged) << "seed " << seed << ": " << r.termination;
    EXPECT_EQ(r.initialization, SmootherInitialization::kFilter) << "seed " << seed;
    EXPECT_LE(r.iterations, 10) << "seed " << seed;
    // The flight's biases are zero; held by the bias prior along the pairs,
    // the estimate stays within a prior sigma (0.5 m/s^2) of them.
    EXPECT_LT(p->Biases(0).accel.norm(), 0.5) << "seed " << seed;
  }
}

TEST(BatchSmoother, AWanderingYawRateBiasIsSeededByASecondFilterPass) {
  // Paper case 1 hovers for 50 s above its landmarks, where the yaw rate is
  // barely seen, then accelerates without turning. From the exact start
  // (seed 2) the first forward pass's yaw-rate bias wandered to -0.03 rad/s
  // (sigma 0.005, the truth 0) and its yaw 88 degrees before the
  // acceleration; the solve took 26 iterations from that start. A second pass
  // started from the first pass's biases wanders no more, and the solve
  // takes 6 to the same optimum as the growing windows'.
  SimulationOptions sim_options;
  sim_options.seed = 2;
  sim_options.exact_initial = true;
  const Dataset d = SimulateDataset(LoadScenario("paper-case-1").value(), sim_options).value().dataset;
  for (BiasMode biases : {BiasMode::kConstant, BiasMode::kRandomWalk}) {
    Dataset flight = d;
    flight.config.imu.accel_bias_random_walk = biases == BiasMode::kRandomWalk ? 1e-3 : 0.0;
    flight.config.imu.gyro_bias_random_walk = biases == BiasMode::kRandomWalk ? 1e-5 : 0.0;
    SmootherOptions o;
    o.progress = false;
    o.biases = biases;
    std::unique_ptr<SmootherProblem> p = SmootherProblem::Build(flight, o).value();
    const SolveReport r = Solve(o, p.get());
    ASSERT_TRUE(r.converged) << ToString(biases) << ": " << r.termination;
    EXPECT_EQ(r.initialization, SmootherInitialization::kFilter) << ToString(biases);
    EXPECT_LE(r.iterations, 10) << ToString(biases);

    SmootherOptions windows = o;
    windows.initialization = SmootherInitialization::kWindows;
    std::unique_ptr<SmootherProblem> q = SmootherProblem::Build(flight, windows).value();
    const SolveReport rw = Solve(windows, q.get());
    ASSERT_TRUE(rw.converged) << ToString(biases) << ": " << rw.termination;
    EXPECT_NEAR(r.final_cost, rw.final_cost, 1e-6 * rw.final_cost) << ToString(biases);
  }
}

TEST(BatchSmoother, RefusesDatasetsItCannotWeigh) {
  SimulatedDataset sim = ExactDataset("paper-case-2");
  SmootherOptions options;
  sim.dataset.config.imu.gyro_noise = 0.0;
  const auto zero_noise = SmootherProblem::Build(sim.dataset, options);
  ASSERT_FALSE(zero_noise.ok());
  EXPECT_NE(zero_noise.status().message().find("must be positive"), std::string::npos);
  sim = ExactDataset("paper-case-2");
  sim.dataset.config.prior.reset();
  const auto no_prior = SmootherProblem::Build(sim.dataset, options);
  ASSERT_FALSE(no_prior.ok());
  EXPECT_NE(no_prior.status().message().find("no prior"), std::string::npos);
  options.gauge = GaugeMode::kFree;
  EXPECT_TRUE(SmootherProblem::Build(sim.dataset, options).ok());
}

TEST(BatchSmoother, NonFiniteValuesAreNamedBeforeCeresMeetsThem) {
  // Every observation of landmark 1 is (0, 0, 0): the landmark starts on the
  // vehicle, where the measurement has no Jacobian.
  SimulatedDataset sim = ExactDataset("paper-case-2");
  for (Observation& o : sim.dataset.observations) {
    if (o.landmark_id == 1) o.z.setZero();
  }
  const auto at_vehicle = SmootherProblem::Build(sim.dataset, {});
  ASSERT_FALSE(at_vehicle.ok());
  EXPECT_NE(at_vehicle.status().message().find("landmark 1"), std::string::npos) << at_vehicle.status().message();
  EXPECT_NE(at_vehicle.status().message().find("keyframe at t = "), std::string::npos);
  // An absurd IMU reading: the INS leaves the doubles.
  sim = ExactDataset("paper-case-2");
  sim.dataset.imu[500].f_b.z() = 1e300;
  const auto diverged = SmootherProblem::Build(sim.dataset, {});
  ASSERT_FALSE(diverged.ok());
  // Named by the file and the interval after the reading (the INS, or the
  // IMU factor's covariance, overflows there).
  EXPECT_NE(diverged.status().message().find("imu.csv"), std::string::npos) << diverged.status().message();
  EXPECT_NE(diverged.status().message().find("5040000000"), std::string::npos) << diverged.status().message();
}

}  // namespace
}  // namespace obslam
