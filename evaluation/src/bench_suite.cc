#include "obslam/evaluation/bench_suite.h"

#include <cmath>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/simulation.h"
#include "obslam/core/text_table.h"
#include "obslam/core/units.h"

namespace obslam::evaluation {

namespace {

nlohmann::ordered_json FinalStd(const EstimatorSeries& s) {
  const Eigen::Matrix<double, 9, 1>& u = s.uncertainty.back().vehicle_std;
  return {{"position_m", {u[0], u[1], u[2]}},
          {"velocity_mps", {u[3], u[4], u[5]}},
          {"roll_deg", u[6] * kRadToDeg},
          {"pitch_deg", u[7] * kRadToDeg},
          {"yaw_deg", u[8] * kRadToDeg}};
}

std::string PaperTable(const PaperReproduction& r) {
  TextTable table({"estimator", "std p_x [m]", "std v_y [m/s]", "std yaw [deg]", "std m2-p |.| [m]",
                   "RMSE p [m]", "time [s]"});
  for (const EstimatorSeries& s : r.estimators) {
    const EpochUncertainty& u = s.uncertainty.back();
    const nlohmann::ordered_json& j = s.summary;
    const std::string rmse = j.contains("rmse") ? FormatG(j["rmse"]["position_m"].get<double>(), 3) : "-";
    table.AddRow({s.name, FormatG(u.vehicle_std[0], 3), FormatG(u.vehicle_std[4], 3),
                  FormatG(u.vehicle_std[8] * kRadToDeg, 3), FormatG(u.feature2_relative_std.norm(), 3), rmse,
                  FormatF(j["wall_time_s"].get<double>(), 3)});
  }
  return table.Render();
}

}  // namespace

Scenario MonteCarloPaperScenario() {
  Scenario s = LoadScenario("paper-section-6").value();
  s.prior->attitude_var = 1e-3;
  s.name = "paper-section-6 (attitude prior 1e-3 rad^2)";
  return s;
}

StatusOr<BenchSuiteResult> RunBenchSuite(const BenchSuiteOptions& o) {
  BenchSuiteResult r;
  const auto progress = [&](const std::string& line) {
    if (o.progress) o.progress(line);
  };
  if (o.paper) {
    progress("paper scenario: simulating, then the covariance simulations, the EKFs and the smoother");
    StatusOr<Scenario> s = LoadScenario("paper-section-6");
    if (!s.ok()) return s.status();
    SimulationOptions sim;
    sim.seed = o.seed;
    sim.exact_initial = true;
    StatusOr<SimulatedDataset> d = SimulateDataset(s.value(), sim);
    if (!d.ok()) return d.status();
    r.paper_dataset = std::move(d).value().dataset;
    StatusOr<PaperReproduction> paper = ReproducePaperFigures(*r.paper_dataset, {});
    if (!paper.ok()) return paper.status();
    r.paper = std::move(paper).value();
  }
  const auto monte_carlo = [&](const Scenario& s, std::optional<MonteCarloResult>* out) {
    MonteCarloOptions mc = o.monte_carlo_options;
    mc.first_seed = o.seed;
    progress("Monte Carlo: " + std::to_string(mc.runs) + " runs of " + s.name);
    StatusOr<MonteCarloResult> result = RunMonteCarlo(s, mc);
    if (!result.ok()) return result.status();
    *out = std::move(result).value();
    return Status::Ok();
  };
  if (o.monte_carlo) {
    const Scenario s = o.monte_carlo_scenario.value_or(MonteCarloPaperScenario());
    if (Status st = monte_carlo(s, &r.monte_carlo); !st.ok()) return st;
  }
  if (o.large_prior) {
    StatusOr<Scenario> s = LoadScenario("large-attitude-error");
    if (!s.ok()) return s.status();
    if (Status st = monte_carlo(s.value(), &r.large_prior); !st.ok()) return st;
  }
  if (o.real_imu_scenario) {
    if (Status st = monte_carlo(*o.real_imu_scenario, &r.real_imu); !st.ok()) return st;
  }
  r.real_imu_skipped = o.real_imu_skipped;
  if (o.map_size) {
    progress("timing against map size");
    StatusOr<std::vector<MapSizePoint>> points = TimeAgainstMapSize(o.map_size_options);
    if (!points.ok()) return points.status();
    r.map_size = std::move(points).value();
  }
  return r;
}

nlohmann::ordered_json BenchSuiteResult::Summary() const {
  nlohmann::ordered_json j;
  if (monte_carlo) {
    j["estimators"] = monte_carlo->EstimatorsJson();
    j["monte_carlo"] = {{"scenario", monte_carlo->scenario},
                        {"runs", monte_carlo->runs},
                        {"bounds_95",
                         {{"dof3", {monte_carlo->bounds3.lower, monte_carlo->bounds3.upper}},
                          {"dof1", {monte_carlo->bounds1.lower, monte_carlo->bounds1.upper}},
                          {"dof6", {monte_carlo->bounds6.lower, monte_carlo->bounds6.upper}}}}};
  }
  if (large_prior) {
    j["large_prior"] = {{"scenario", large_prior->scenario},
                        {"runs", large_prior->runs},
                        {"estimators", large_prior->EstimatorsJson()}};
  }
  if (real_imu) {
    j["real_imu"] = {{"scenario", real_imu->scenario}, {"runs", real_imu->runs}, {"estimators", real_imu->EstimatorsJson()}};
  } else if (!real_imu_skipped.empty()) {
    j["real_imu"] = {{"skipped", real_imu_skipped}};
  }
  if (paper) {
    for (const EstimatorSeries& s : paper->estimators) {
      j["paper"][s.name] = {{"summary", s.summary}, {"final_std", FinalStd(s)}};
    }
  }
  if (map_size) {
    j["map_size"] = nlohmann::ordered_json::array();
    for (const MapSizePoint& p : *map_size) {
      j["map_size"].push_back({{"landmarks", p.landmarks},
                               {"observations", p.observations},
                               {"ekf_state", p.ekf_state},
                               {"ekf_s", p.ekf_s},
                               {"batch_s", p.batch_s}});
    }
  }
  return j;
}

std::string BenchSuiteResult::Text() const {
  std::string out;
  if (paper) out += "Paper scenario (Section 6), at the last epoch:\n" + PaperTable(*paper);
  if (monte_carlo) out += "\nMonte Carlo, " + monte_carlo->scenario + ":\n" + FormatMonteCarloTable(*monte_carlo);
  if (large_prior) out += "\nMonte Carlo, " + large_prior->scenario + ":\n" + FormatMonteCarloTable(*large_prior);
  if (real_imu) out += "\nMonte Carlo, " + real_imu->scenario + ":\n" + FormatMonteCarloTable(*real_imu);
  if (map_size) {
    TextTable table({"landmarks", "observations", "EKF state", "EKF [s]", "batch [s]"});
    for (const MapSizePoint& p : *map_size) {
      table.AddRow({std::to_string(p.landmarks), std::to_string(p.observations), std::to_string(p.ekf_state),
                    FormatG(p.ekf_s, 3), FormatG(p.batch_s, 3)});
    }
    out += "\nWall time against map size (batch: solve and marginal covariances):\n" + table.Render();
  }
  return out;
}

Status WriteBenchCsv(const std::string& dir, const BenchSuiteResult& r) {
  if (r.paper) {
    if (Status s = WritePaperCsv(dir, *r.paper); !s.ok()) return s;
  }
  if (r.monte_carlo) {
    if (Status s = WriteMonteCarloCsv(dir, *r.monte_carlo); !s.ok()) return s;
  }
  if (r.large_prior) {
    if (Status s = WriteMonteCarloCsv(dir, *r.large_prior, "large_prior_"); !s.ok()) return s;
  }
  if (r.real_imu) {
    if (Status s = WriteMonteCarloCsv(dir, *r.real_imu, "real_imu_"); !s.ok()) return s;
  }
  if (r.map_size) {
    if (Status s = WriteMapSizeCsv(dir, *r.map_size); !s.ok()) return s;
  }
  return Status::Ok();
}

}  // namespace obslam::evaluation
