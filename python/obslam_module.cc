// The Python module `obslam`: the command line's work as functions, with
// numpy arrays for trajectories, covariances and null-space bases and dicts
// for reports (the keys of the command line's JSON). Errors raise
// obslam.Error with the command line's message; a bad option value raises
// ValueError. Times are seconds, positions metres, attitudes quaternions
// q_nb (body to nav, x y z w, as TUM) in the ENU navigation frame.

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/dataset_io.h"
#include "obslam/core/message_text.h"
#include "obslam/core/simulation.h"
#include "obslam/core/time.h"
#include "obslam/diagnostics/dataset_gauges.h"
#include "obslam/diagnostics/gauge_report.h"
#include "obslam/diagnostics/observability_analysis.h"
#include "obslam/diagnostics/observability_report.h"
#include "obslam/diagnostics/observed_flight.h"
#include "obslam/report/estimator_summary.h"
#include "obslam/report/truth_evaluation.h"
#include "obslam/solver/ekf_run.h"
#include "obslam/solver/noise_consistency.h"
#include "obslam/solver/refine.h"

namespace py = pybind11;

namespace obslam::python {
namespace {

// Raised as obslam.Error (registered at import). A C++ exception, so that it
// may be thrown where the GIL is released (the long computations): pybind11
// translates it holding the GIL.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void Raise(const std::string& message) { throw Error(message); }

template <typename T>
T Take(StatusOr<T> value) {
  if (!value.ok()) Raise(value.status().message());
  return std::move(value).value();
}

// An option given as a string, parsed by the enum's FromString.
template <typename Enum>
Enum Parse(const std::string& name, const std::string& text, const char* choices) {
  Enum value{};
  if (!FromString(text, &value)) {
    throw py::value_error(name + " must be " + choices + ", got " + QuoteForMessage(text));
  }
  return value;
}

py::object ToPython(const nlohmann::ordered_json& j) {
  switch (j.type()) {
    case nlohmann::ordered_json::value_t::null:
      return py::none();
    case nlohmann::ordered_json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::ordered_json::value_t::number_integer:
      return py::int_(j.get<long long>());
    case nlohmann::ordered_json::value_t::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case nlohmann::ordered_json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::ordered_json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::ordered_json::value_t::array: {
      py::list list;
      for (const auto& item : j) list.append(ToPython(item));
      return std::move(list);
    }
    case nlohmann::ordered_json::value_t::object: {
      py::dict dict;
      for (const auto& [key, item] : j.items()) dict[py::str(key)] = ToPython(item);
      return std::move(dict);
    }
    default:
      return py::none();
  }
}

Eigen::VectorXd Seconds(const std::vector<TimeNs>& t_ns) {
  Eigen::VectorXd t(static_cast<Eigen::Index>(t_ns.size()));
  for (std::size_t i = 0; i < t_ns.size(); ++i) t[static_cast<Eigen::Index>(i)] = ToSeconds(t_ns[i]);
  return t;
}

// Rows of a (n, k) array from the vectors get(x) of a sequence.
template <typename Seq, typename Get>
Eigen::MatrixXd Rows(const Seq& seq, int k, Get get) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(seq.size()), k);
  Eigen::Index i = 0;
  for (const auto& x : seq) out.row(i++) = get(x).transpose();
  return out;
}

Eigen::Vector4d Xyzw(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }

// A (n, a, b) numpy array of n equal-size matrices.
template <typename M>
py::array_t<double> Stack(const std::vector<M>& mats) {
  const py::ssize_t n = static_cast<py::ssize_t>(mats.size());
  py::array_t<double> out({n, static_cast<py::ssize_t>(M::RowsAtCompileTime), static_cast<py::ssize_t>(M::ColsAtCompileTime)});
  auto a = out.template mutable_unchecked<3>();
  for (py::ssize_t k = 0; k < n; ++k) {
    for (py::ssize_t i = 0; i < a.shape(1); ++i) {
      for (py::ssize_t j = 0; j < a.shape(2); ++j) a(k, i, j) = mats[static_cast<std::size_t>(k)](i, j);
    }
  }
  return out;
}

py::dict Landmarks(const std::vector<LandmarkSpec>& landmarks) {
  py::dict d;
  std::vector<int> ids;
  std::vector<bool> known;
  for (const LandmarkSpec& l : landmarks) {
    ids.push_back(l.id);
    known.push_back(l.known);
  }
  d["id"] = ids;
  d["position"] = Rows(landmarks, 3, [](const LandmarkSpec& l) { return l.m_n; });
  d["known"] = known;
  return d;
}

// An estimator's output: the trajectory, its covariances and the map.
py::dict EstimateDict(const TrajectoryEstimate& e, const nlohmann::ordered_json& summary) {
  py::dict d;
  d["summary"] = ToPython(summary);
  d["t"] = Seconds(e.t_ns);
  d["position"] = Rows(e.states, 3, [](const NavState& s) { return s.p_n; });
  d["velocity"] = Rows(e.states, 3, [](const NavState& s) { return s.v_n; });
  d["attitude"] = Rows(e.states, 4, [](const NavState& s) { return Xyzw(Eigen::Quaterniond(s.C_nb)); });
  // Of (dp, dv, psi) per state; an empty (0, 9, 9) array when not computed.
  d["covariance"] = Stack(e.covariances);
  d["landmarks"] = Landmarks(e.landmarks);
  d["landmark_covariance"] = Stack(e.landmark_covariances);
  if (!e.biases.empty()) {
    d["accel_bias"] = Rows(e.biases, 3, [](const ImuBiases& b) { return b.accel; });
    d["gyro_bias"] = Rows(e.biases, 3, [](const ImuBiases& b) { return b.gyro; });
    d["bias_covariance"] = Stack(e.bias_covariances);
  }
  return d;
}

void Warn(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) {
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
  }
}

Dataset PySimulate(const std::string& scenario, std::uint64_t seed, bool exact_initial) {
  const Scenario s = Take(LoadScenario(scenario));
  SimulationOptions options;
  options.seed = seed;
  options.exact_initial = exact_initial;
  py::gil_scoped_release release;
  return Take(SimulateDataset(s, options)).dataset;
}

Dataset PyRead(const std::string& dir) {
  std::vector<std::string> warnings;
  Dataset d = Take(ReadDataset(dir, &warnings, DatasetUse::kEstimation));
  Warn(warnings);
  return d;
}

// As `obslam simulate --out DIR`: DIR is replaced only when obslam wrote it.
void PyWrite(const Dataset& dataset, const std::string& dir, bool overwrite) {
  OutputFolderOptions options;
  options.command = kDatasetCommand;
  options.overwrite = overwrite;
  OutputFolder folder = Take(OutputFolder::Prepare(dir, options));
  if (Status s = WriteDataset(&folder, dataset); !s.ok()) Raise(s.message());
}

// "auto" or a BiasMode, as --biases.
std::optional<BiasMode> ParseBiases(const std::string& text) {
  if (text == "auto") return std::nullopt;
  return Parse<BiasMode>("biases", text, "auto, none, constant or random_walk");
}

SmootherOptions Smoother(const std::string& gauge, const std::string& biases, int max_iterations,
                         const std::string& robust_loss = "none") {
  SmootherOptions o;
  o.gauge = Parse<GaugeMode>("gauge", gauge, "prior, fixed or free");
  o.robust_loss = Parse<RobustLoss>("robust_loss", robust_loss, "none, huber or cauchy");
  o.biases = ParseBiases(biases);
  if (max_iterations < 1) throw py::value_error("max_iterations must be positive");
  o.max_iterations = max_iterations;
  o.progress = false;
  return o;
}

py::dict PyObservability(const std::optional<std::string>& scenario, const Dataset* dataset, const std::string& sign,
                         const std::string& biases) {
  if (scenario.has_value() == (dataset != nullptr)) {
    throw py::value_error("observability needs scenario= or dataset= (one of them)");
  }
  ObservabilityOptions options;
  options.sign = Parse<AttitudeSign>("sign", sign, "consistent or paper");
  const std::optional<BiasMode> bias_mode = ParseBiases(biases);
  options.biases = bias_mode == BiasMode::kConstant || bias_mode == BiasMode::kRandomWalk;
  if (options.biases && options.sign == AttitudeSign::kPaper) {
    throw py::value_error("biases=" + biases + " has the consistent attitude sign only (not sign='paper')");
  }
  ObservabilityReport report;
  if (scenario) {
    const Scenario s = Take(LoadScenario(*scenario));
    py::gil_scoped_release release;
    report = Take(AnalyzeObservability(s, options));
  } else {
    DatasetFlightOptions flight_options;
    flight_options.smoother.progress = false;
    flight_options.smoother.biases = bias_mode;
    py::gil_scoped_release release;
    const ObservedFlight flight = Take(ObservedFlightOfDataset(*dataset, "dataset", flight_options));
    report = Take(AnalyzeObservability(flight, options));
  }
  py::dict d = ToPython(ObservabilityJson(report));
  // Orthonormal null-space bases, (columns, nullity): x0 = (dp, dv, psi), then dm per landmark;
  // the never-seen landmarks' axes last.
  d["time_varying_null_space"] = report.time_varying.rank.NullBasis();
  if (report.has_pwcs) d["pwcs_null_space"] = report.pwcs.rank.NullBasis();
  // With biases: x0 = (dp, dv, psi, db_a, db_g), then dm per landmark.
  if (report.has_biases) d["with_biases_null_space"] = report.biased.rank.NullBasis();
  return d;
}

py::dict PyRefine(const Dataset& dataset, const std::string& gauge, const std::string& biases, int max_iterations,
                  bool covariance, const std::string& robust_loss, const std::string& noise_model,
                  double keyframe_interval) {
  RefineOptions options;
  options.smoother = Smoother(gauge, biases, max_iterations, robust_loss);
  if (!(keyframe_interval >= 0.0 && keyframe_interval <= kMaxKeyframeIntervalS)) {
    throw py::value_error("keyframe_interval must be a number of seconds in [0, 1e6]");
  }
  options.smoother.keyframe_interval_s = keyframe_interval;
  options.covariance = covariance;
  options.noise_model = Parse<NoiseModel>("noise_model", noise_model, "estimated or stated");
  RefineResult r = [&] {
    py::gil_scoped_release release;
    return Take(obslam::Refine(dataset, options));
  }();
  const nlohmann::ordered_json summary = RefineSummaryJson(r, EvaluateAgainstTruth(dataset, r));
  Warn(summary["warnings"].get<std::vector<std::string>>());
  if (!r.solve.converged) Raise("the solve did not converge (" + r.solve.termination + ")");
  return EstimateDict(r.Estimate(), summary);
}

// The dataset with each named noise group's sigmas scaled (refine's
// summary['noise']['sigma_scale']).
Dataset Weighted(const Dataset& dataset, const std::map<std::string, double>& noise_scales) {
  Dataset weighted = dataset;
  for (const auto& [name, scale] : noise_scales) {
    NoiseGroup group;
    if (!FromString(name, &group)) {
      throw py::value_error("noise_scales: " + QuoteForMessage(name) +
                            " is not a noise group (imu, bias_random_walk, camera, position_fixes, priors)");
    }
    if (!std::isfinite(scale) || !(scale > 0.0)) {
      throw py::value_error("noise_scales['" + name + "'] must be a positive finite number");
    }
    ScaleNoise(group, scale, &weighted);
  }
  return weighted;
}

py::dict PyEkf(const Dataset& dataset, const std::string& variant, const std::string& biases,
             const std::string& alignment, const std::string& update,
             const std::map<std::string, double>& noise_scales) {
  EkfOptions options;
  options.variant = Parse<EkfVariant>("variant", variant, "standard, fej, invariant or truth");
  options.biases = ParseBiases(biases);
  options.alignment = Parse<StartAlignment>("alignment", alignment, "auto, on or off");
  options.update = Parse<EkfUpdate>("update", update, "iterated, stacked or sequential");
  const Dataset weighted = Weighted(dataset, noise_scales);
  EkfResult r = [&] {
    py::gil_scoped_release release;
    return Take(RunEkf(weighted, options));
  }();
  const nlohmann::ordered_json summary = EkfSummaryJson(r, EvaluateAgainstTruth(weighted, r));
  Warn(summary["warnings"].get<std::vector<std::string>>());
  py::dict d = EstimateDict(r.estimate, summary);
  d["lost"] = r.lost.has_value();
  return d;
}

py::dict PyGauge(const Dataset& dataset, const std::string& at, const std::string& gauge, const std::string& biases) {
  const Linearization linearization = Parse<Linearization>("at", at, "solution or initial");
  const SmootherOptions smoother = Smoother(gauge, biases, 100);
  GaugeReport report = [&] {
    py::gil_scoped_release release;
    return Take(AnalyzeDatasetGauges(dataset, smoother, GaugeOptions{}, linearization));
  }();
  nlohmann::ordered_json j = GaugeJson(report);
  j["linearization"] = at;
  py::dict d = ToPython(j);
  // Orthonormal bases over the problem's columns (keyframe (dp, dv, psi),
  // biases, landmarks): what the data leave free, and the problem as posed.
  d["data_null_space"] = report.data.basis;
  d["posed_null_space"] = report.posed.basis;
  return d;
}

}  // namespace
}  // namespace obslam::python

PYBIND11_MODULE(obslam, m) {
  using namespace obslam;          // NOLINT: the module's body names the library's types
  using namespace obslam::python;  // NOLINT
  m.doc() = "obslam: observability analysis, batch smoothing and EKFs for inertial SLAM";
  py::register_exception<Error>(m, "Error", PyExc_RuntimeError);

  py::class_<Dataset>(m, "Dataset", "A dataset folder's content (IMU, observations, ground truth, map).")
      .def_property_readonly("imu", [](const Dataset& d) {
        py::dict imu;
        std::vector<TimeNs> t;
        for (const ImuSample& s : d.imu) t.push_back(s.t_ns);
        imu["t"] = Seconds(t);
        imu["gyro"] = Rows(d.imu, 3, [](const ImuSample& s) { return s.omega_b; });
        imu["accel"] = Rows(d.imu, 3, [](const ImuSample& s) { return s.f_b; });
        return imu;
      }, "dict of t [s] (n,), gyro [rad/s] (n, 3), accel (specific force) [m/s^2] (n, 3)")
      .def_property_readonly("observations", [](const Dataset& d) {
        py::dict obs;
        std::vector<TimeNs> t;
        std::vector<int> id;
        for (const Observation& o : d.observations) {
          t.push_back(o.t_ns);
          id.push_back(o.landmark_id);
        }
        obs["t"] = Seconds(t);
        obs["landmark_id"] = id;
        obs["z"] = Rows(d.observations, 3, [](const Observation& o) { return o.z; });
        return obs;
      }, "dict of t [s], landmark_id, z (n, 3): the camera's measurements")
      .def_property_readonly("truth", [](const Dataset& d) -> py::object {
        if (!d.groundtruth) return py::none();
        py::dict truth;
        std::vector<TimeNs> t;
        for (const StampedPose& p : *d.groundtruth) t.push_back(p.t_ns);
        truth["t"] = Seconds(t);
        truth["position"] = Rows(*d.groundtruth, 3, [](const StampedPose& p) { return p.p_n; });
        truth["attitude"] = Rows(*d.groundtruth, 4, [](const StampedPose& p) { return Xyzw(p.q_nb); });
        return std::move(truth);
      }, "dict of t [s], position (n, 3), attitude q_nb x y z w (n, 4), or None")
      .def_property_readonly("landmarks", [](const Dataset& d) -> py::object {
        if (!d.landmarks) return py::none();
        return Landmarks(*d.landmarks);
      }, "dict of id, position (n, 3), known (surveyed), or None")
      .def("write", &PyWrite, py::arg("dir"), py::arg("overwrite") = false,
           "Writes the dataset folder (as obslam simulate --out); replaces only a folder obslam wrote.");

  m.def("simulate", &PySimulate, py::arg("scenario"), py::arg("seed") = 1, py::arg("exact_initial") = false,
        "Simulates a scenario (a built-in name such as 'paper-section-6', or a YAML file).");
  m.def("read_dataset", &PyRead, py::arg("dir"), "Reads a dataset folder (warnings as UserWarning).");
  m.def("builtin_scenarios", [] {
        std::vector<std::string> names;
        for (const BuiltinScenario& b : BuiltinScenarios()) names.push_back(b.name);
        return names;
      }, "Names of the built-in scenarios.");
  m.def("observability", [](std::optional<std::string> scenario, const Dataset* dataset, const std::string& sign,
                             const std::string& biases) { return PyObservability(scenario, dataset, sign, biases); },
        py::arg("scenario") = py::none(), py::arg("dataset") = nullptr, py::arg("sign") = "consistent",
        py::arg("biases") = "auto",
        "The PWCS and time-varying observability analyses of a scenario or a dataset (obslam observability); "
        "biases='constant' or 'random_walk' adds the analysis with constant bias errors ('with_biases').");
  m.def("refine", &PyRefine, py::arg("dataset"), py::arg("gauge") = "prior", py::arg("biases") = "auto",
        py::arg("max_iterations") = 100, py::arg("covariance") = true, py::arg("robust_loss") = "none",
        py::arg("noise_model") = "estimated", py::arg("keyframe_interval") = 0.0,
        "The batch smoother over a dataset (obslam refine): trajectory, covariances, map and summary "
        "(summary['noise']: the variance factor of each sensor's noise). keyframe_interval: keyframes "
        "that many seconds apart, the camera epochs between them seen through the IMU (refine "
        "--keyframe_interval).");
  m.def("ekf", &PyEkf, py::arg("dataset"), py::arg("variant") = "standard", py::arg("biases") = "auto",
        py::arg("alignment") = "auto", py::arg("update") = "iterated",
        py::arg("noise_scales") = std::map<std::string, double>{},
        "An error-state EKF over a dataset (obslam ekf); 'lost' says whether it diverged. noise_scales: "
        "each sensor's stated sigmas times its scale, e.g. refine's summary['noise']['sigma_scale'] "
        "(obslam ekf --noise_from).");
  m.def("gauge", &PyGauge, py::arg("dataset"), py::arg("at") = "solution", py::arg("gauge") = "prior",
        py::arg("biases") = "auto", "The gauge analysis of a dataset's smoother problem (obslam gauge).");
}
