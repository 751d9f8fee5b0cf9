// The batch smoother's speed and memory (issue 4):
//   1. the paper's Section-6 scenario (100 s, 100 Hz IMU, 25 Hz camera,
//      keyframes at the camera rate): full solve, target < 0.5 s;
//   2. a 600 s flight with 6,000 keyframes (10 Hz) and 1,000 landmarks each
//      seen from ~20 keyframes: solve < 2 s and < 200 MB peak on 2 cores, time
//      per iteration split into evaluation and linear solve, both Ceres linear
//      solvers; marginal covariances of every state and landmark < 1.5 s;
//   3. scaling with the flight's length (fixed landmark density) and with
//      the number of landmarks, with the log-log slope against length;
//   4. 1 against 2 threads (Ceres num_threads) on the flights of 1 and 2:
//      times, and the final costs' relative difference.
// Reference: GTSAM 4.3's batch LM with ImuFactor on the same dataset folders,
// side by side on the same 2 cores, started from obslam's initial estimate
// (from the dead-reckoned INS it did not converge), as measured for issue 13:
// on section 2's corridor it solves in 0.82 s, obslam in 0.32x that (0.19x on
// paper Section 6); obslam's covariances take 0.38x (0.45x) of GTSAM's
// Marginals; GTSAM's peak memory is 109 MB (35 MB), obslam's 167 MB (61 MB).
// (The figures quoted here before, 2.3 s and 110 MB, were of another problem:
// 6,001 keyframes with range/bearing factors.)
//
//   build/benchmarks/smoother_scale [--runs=3] [--csv=scaling.csv] [--quick]
//   build/benchmarks/smoother_scale --length=1200 [--progress]   (one flight)
//   build/benchmarks/smoother_scale --threads_only                 (section 4)

#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <utility>

#include <ceres/covariance.h>
#include <gflags/gflags.h>

#include "obslam/evaluation/benchmark_flights.h"
#include "obslam/evaluation/benchmark_utils.h"
#include "obslam/evaluation/refine_figures.h"
#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/resident_memory.h"
#include "obslam/core/simulation.h"
#include "obslam/report/truth_evaluation.h"
#include "obslam/solver/refine.h"

DEFINE_int32(runs, 3, "timed runs per configuration (the median is reported)");
DEFINE_string(csv, "", "write the scaling table to this CSV file");
DEFINE_bool(quick, false, "small sizes only (a smoke run)");
DEFINE_double(length, 0.0,
              "measure only the scaling sweep's flight of this length [s] (landmark density of the 600 s flight)");
DEFINE_bool(threads_only, false, "only section 4 (1 against 2 threads)");
DEFINE_bool(progress, false, "print the solver's per-iteration lines (timings then include printing)");

namespace obslam::evaluation {
namespace {

struct Timing {
  double solve_s = 0.0, covariance_s = 0.0, per_iteration_s = 0.0, evaluation_s = 0.0, linear_s = 0.0;
  double rss_mb = 0.0, rmse_m = 0.0, final_cost = 0.0;
  PhaseMemoryMb phase_mb = {};  // with covariances: refine's peak per phase
  int iterations = 0, keyframes = 0, observations = 0;
  bool ok = false;
  char solver[64] = {};  // POD throughout: the child process sends it through a pipe
};

// Runs `measure` in a child process and returns its Timing with the child's
// peak RSS (at least the peak `measure` found in refine's phases, which reset
// the process's).
Timing InChild(const std::function<Timing()>& measure) {
  return InChildProcess([&] {
           Timing t = measure();
           t.rss_mb = std::max(t.rss_mb, PeakRssMb());
           return t;
         })
      .value_or(Timing{});
}

// Median of `runs` refinements of the dataset.
Timing Measure(const Dataset& d, LinearSolver solver, bool covariance, int threads = 2) {
  return InChild([&] {
    std::vector<Timing> all;
    for (int i = 0; i < std::max(1, FLAGS_runs); ++i) {
      RefineOptions o;
      o.smoother.progress = FLAGS_progress;
      o.smoother.linear_solver = solver;
      o.smoother.num_threads = threads;
      o.covariance = covariance;
      o.memory_per_phase = covariance;
      // Without covariances the solve alone: the noise test (refine.h's
      // NoiseModel) factors the information once more, which is measured
      // with the covariances.
      if (!covariance) {
        o.noise_model = NoiseModel::kStated;
        o.noise_check = false;
      }
      StatusOr<RefineResult> r = Refine(d, o);
      Timing t;
      if (r.ok() && r.value().solve.converged) {
        const RefineResult& x = r.value();
        t.ok = true;
        t.solve_s = x.build_s + x.solve.total_s;
        t.covariance_s = x.covariances ? x.covariances->seconds : 0.0;
        t.iterations = x.solve.iterations + x.solve.initialization_iterations;
        t.final_cost = x.solve.final_cost;
        t.per_iteration_s = (x.solve.total_s - x.solve.initialization_s) / std::max(1, x.solve.iterations);
        t.evaluation_s = x.solve.evaluation_s / std::max(1, x.solve.iterations);
        t.linear_s = x.solve.linear_solver_s / std::max(1, x.solve.iterations);
        const TruthEvaluation truth = EvaluateAgainstTruth(d, x);
        t.rmse_m = truth.rmse ? truth.rmse->position_m : -1.0;
        t.keyframes = x.problem->num_keyframes();
        t.observations = x.problem->num_observations();
        std::snprintf(t.solver, sizeof(t.solver), "%s", x.solve.linear_solver.c_str());
        t.phase_mb = PhaseMemoryOf(x);
        t.rss_mb = PhaseMemory::Peak(x.peak_memory_mb);
      }
      all.push_back(t);
    }
    double peak_mb = 0.0;
    for (const Timing& t : all) peak_mb = std::max(peak_mb, t.rss_mb);
    // The phases of the first run: the later ones' start with what the
    // allocator kept of the runs before.
    const PhaseMemoryMb first_phases = all.front().phase_mb;
    std::sort(all.begin(), all.end(), [](const Timing& a, const Timing& b) { return a.solve_s < b.solve_s; });
    Timing median = all[all.size() / 2];
    std::vector<double> cov;
    for (const Timing& t : all) cov.push_back(t.covariance_s);
    std::sort(cov.begin(), cov.end());
    median.covariance_s = cov[cov.size() / 2];
    median.rss_mb = peak_mb;
    median.phase_mb = first_phases;
    return median;
  });
}

// What the selected inverse replaces: ceres::Covariance (SPARSE_QR on
// SuiteSparse, the rank-revealing choice) for the diagonal block of every
// state and landmark of the problem as posed (prior on the first state), once.
void MeasureCeresCovariance(const Dataset& d) {
  const Timing t = InChild([&] {
    RefineOptions o;
    o.smoother.progress = false;
    o.covariance = false;
    StatusOr<RefineResult> r = Refine(d, o);
    Timing c;
    if (!r.ok() || !r.value().solve.converged) return c;
    SmootherProblem& p = *r.value().problem;
    std::vector<std::pair<const double*, const double*>> blocks;
    for (int k = 0; k < p.num_keyframes(); ++k) blocks.emplace_back(p.state_block(k), p.state_block(k));
    for (int l = 0; l < p.num_landmarks(); ++l) blocks.emplace_back(p.landmark_block(l), p.landmark_block(l));
    ceres::Covariance::Options options;
    options.algorithm_type = ceres::SPARSE_QR;
    options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    options.num_threads = 2;
    ceres::Covariance covariance(options);
    const auto start = std::chrono::steady_clock::now();
    c.ok = covariance.Compute(blocks, &p.problem());
    c.covariance_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return c;
  });
  std::printf("  %-34s %s after %.3f s, %.0f MB peak (refine + covariance)\n", "ceres::Covariance (SPARSE_QR)",
              t.ok ? "computed" : "FAILED", t.covariance_s, t.rss_mb);
}

Dataset Simulate(const Scenario& s) {
  SimulationOptions o;
  o.seed = 7;
  return SimulateDataset(s, o).value().dataset;
}

void Print(const char* what, const Timing& t) {
  if (!t.ok) {
    std::printf("  %-34s FAILED to converge\n", what);
    return;
  }
  std::printf("  %-34s %5d kf %6d obs  solve %6.3f s  %3d it  %6.1f ms/it (eval %5.1f, linear %5.1f)  "
              "cov %6.3f s  %5.0f MB  RMSE %.3f m  [%s]\n",
              what, t.keyframes, t.observations, t.solve_s, t.iterations, 1e3 * t.per_iteration_s,
              1e3 * t.evaluation_s, 1e3 * t.linear_s, t.covariance_s, t.rss_mb, t.rmse_m, t.solver);
  const std::string phases = PhaseMemoryText(t.phase_mb);
  if (!phases.empty()) std::printf("  %-34s peak memory per phase [MB]: %s\n", "", phases.c_str());
}

// The flight of section 2 (600 s, 1,000 landmarks; 60 s, 100 with --quick).
double FlightLength() { return FLAGS_quick ? 60.0 : 600.0; }
int FlightLandmarks() { return FLAGS_quick ? 100 : 1000; }

// Length sweep (section 3): the corridor flight of length L [s] at the
// landmark density of section 2's flight, measured and printed; returns the
// number of landmarks and the timing.
std::pair<int, Timing> MeasureLength(double L) {
  const int n = static_cast<int>(std::round(FlightLandmarks() * L / FlightLength()));
  const Timing t = Measure(Simulate(CorridorFlight(L, n, 10.0, 2)), LinearSolver::kAuto, true);
  char label[64];
  std::snprintf(label, sizeof(label), "length %5.0f s, %4d landmarks", L, n);
  Print(label, t);
  return {n, t};
}

// Section 4: the flights of sections 1 and 2 with 1 and with 2 threads.
void MeasureThreads(const Dataset& paper, const Dataset& big) {
  std::printf("\n4. threads of the residual and Jacobian evaluation and of the covariances (Ceres num_threads)\n");
  for (const auto& [name, flight] : {std::pair<const char*, const Dataset*>{"paper-section-6", &paper},
                                     std::pair<const char*, const Dataset*>{"section 2's flight", &big}}) {
    const Timing one = Measure(*flight, LinearSolver::kAuto, true, 1);
    const Timing two = Measure(*flight, LinearSolver::kAuto, true, 2);
    char label[64];
    std::snprintf(label, sizeof(label), "%s, 1 thread", name);
    Print(label, one);
    std::snprintf(label, sizeof(label), "%s, 2 threads", name);
    Print(label, two);
    if (one.ok && two.ok) {
      std::printf("  %-34s solve %.2fx, covariance %.2fx; final costs differ by %.1e relative, iterations %d and %d\n",
                  "2 threads against 1", two.solve_s / one.solve_s, two.covariance_s / std::max(1e-9, one.covariance_s),
                  std::abs(two.final_cost - one.final_cost) / one.final_cost, one.iterations, two.iterations);
    }
  }
}

}  // namespace
}  // namespace obslam::evaluation

int main(int argc, char** argv) {
  using namespace obslam;
  using namespace obslam::evaluation;
  gflags::ParseCommandLineFlags(&argc, &argv, true);

  if (FLAGS_length > 0.0) {
    MeasureLength(FLAGS_length);
    return 0;
  }

  const Dataset paper = Simulate(LoadScenario("paper-section-6").value());
  const double length = FlightLength();
  const int landmarks = FlightLandmarks();
  const Dataset big = Simulate(CorridorFlight(length, landmarks, 10.0, 1));
  if (FLAGS_threads_only) {
    MeasureThreads(paper, big);
    return 0;
  }
  std::printf("1. paper Section 6 (target: solve < 0.5 s)\n");
  Print("paper-section-6, auto solver", Measure(paper, LinearSolver::kAuto, true));

  std::printf("\n2. %.0f s, 10 Hz keyframes, %d landmarks (targets: solve < 2 s, < 200 MB; covariance < 1.5 s)\n",
              length, landmarks);
  const Timing schur = Measure(big, LinearSolver::kSparseSchur, true);
  const Timing normal = Measure(big, LinearSolver::kSparseNormalCholesky, false);
  Print("sparse_schur (+ covariance)", schur);
  Print("sparse_normal_cholesky", normal);
  Print("auto", Measure(big, LinearSolver::kAuto, false));
  MeasureCeresCovariance(big);

  std::printf("\n3. scaling\n");
  std::vector<std::string> rows;
  const std::vector<double> lengths = FLAGS_quick ? std::vector<double>{30, 60} : std::vector<double>{75, 150, 300, 600, 1200};
  std::vector<double> measured_lengths, solve_s;
  for (double L : lengths) {
    const auto [n, t] = MeasureLength(L);
    if (t.ok) {
      measured_lengths.push_back(L);
      solve_s.push_back(t.solve_s);
      rows.push_back("length," + std::to_string(L) + "," + std::to_string(n) + "," + std::to_string(t.keyframes) + "," +
                     std::to_string(t.solve_s) + "," + std::to_string(t.covariance_s) + "," + std::to_string(t.rss_mb));
    }
  }
  if (measured_lengths.size() >= 2) {
    std::printf("  log-log slope of solve time against length: %.2f (linear: 1)\n", LogLogSlope(measured_lengths, solve_s));
  }
  const std::vector<int> counts = FLAGS_quick ? std::vector<int>{50, 100} : std::vector<int>{250, 500, 1000, 2000};
  for (int n : counts) {
    const Timing t = Measure(Simulate(CorridorFlight(length, n, 10.0, 3)), LinearSolver::kAuto, true);
    char label[64];
    std::snprintf(label, sizeof(label), "length %5.0f s, %4d landmarks", length, n);
    Print(label, t);
    if (t.ok) {
      rows.push_back("landmarks," + std::to_string(length) + "," + std::to_string(n) + "," + std::to_string(t.keyframes) +
                     "," + std::to_string(t.solve_s) + "," + std::to_string(t.covariance_s) + "," + std::to_string(t.rss_mb));
    }
  }
  MeasureThreads(paper, big);

  if (!FLAGS_csv.empty()) {
    std::ofstream out(FLAGS_csv);
    out << "sweep,length_s,landmarks,keyframes,solve_s,covariance_s,peak_rss_mb\n";
    for (const std::string& r : rows) out << r << "\n";
    std::printf("scaling table written to %s\n", FLAGS_csv.c_str());
  }
  return 0;
}
