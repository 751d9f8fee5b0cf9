#include "obslam/diagnostics/observability_report.h"

#include <cmath>

#include "obslam/core/text_table.h"

namespace obslam {

namespace {

std::string Join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : sep) + s;
  return out.empty() ? "(none)" : out;
}

constexpr std::size_t kListedNeverSeen = 12;  // more are counted, with the first six ids

std::string JoinIds(const std::vector<int>& ids) {
  std::string out;
  for (int id : ids) out += (out.empty() ? "" : ",") + std::to_string(id);
  return out.empty() ? "-" : out;
}

std::string Vector(const Eigen::Vector3d& v) {
  return "(" + FormatG(v.x(), 4) + ", " + FormatG(v.y(), 4) + ", " + FormatG(v.z(), 4) + ")";
}

std::string Gap(double gap) { return std::isinf(gap) ? "inf" : FormatG(gap, 2); }

std::string NullSpaceText(const SubspaceAnalysis& a) { return a.null_space.Text(); }

std::string ModesText(const SubspaceAnalysis& a) {
  std::string text = Join(a.modes.named, ", ");
  if (a.modes.unnamed_dimension > 0) {
    text += " + " + std::to_string(a.modes.unnamed_dimension) + " unnamed combination(s)";
  }
  return text;
}

nlohmann::ordered_json SubspaceJson(const SubspaceAnalysis& a) {
  nlohmann::ordered_json j;
  j["rank"] = a.rank.rank;
  j["weak"] = a.rank.weak;
  j["nullity"] = a.rank.nullity();
  j["states"] = a.rank.columns;
  j["gap"] = std::isinf(a.rank.gap) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(a.rank.gap);
  j["method"] = ToString(a.method);
  j["rows"] = a.rows;
  j["singular_values"] = std::vector<double>(a.rank.singular_values.data(),
                                             a.rank.singular_values.data() + a.rank.singular_values.size());
  j["null_space"] = a.null_space.gauges;
  j["unexplained"] = a.null_space.unexplained;
  j["observable_modes"] = a.modes.named;
  j["unnamed_observable_dimensions"] = a.modes.unnamed_dimension;
  return j;
}

// The analysis with constant bias errors, when asked for.
std::string BiasText(const ObservabilityReport& r) {
  if (!r.has_biases) return "";
  const SubspaceAnalysis& a = r.biased;
  std::string out = "\nWith constant IMU biases (time-varying TOM over dp, dv, psi, dba, dbg, dm): rank " +
                    std::to_string(a.rank.rank) + " of " + std::to_string(a.rank.columns) + ", nullity " +
                    std::to_string(a.rank.nullity()) + ", gap " + Gap(a.rank.gap) +
                    (a.rank.weak > 0 ? ", weak " + std::to_string(a.rank.weak) : "") + ", " + ToString(a.method) +
                    "\n  null space:       " + NullSpaceText(a) + "\n  observable modes: " + ModesText(a) + "\n";
  TextTable directions({"direction", "with biases", "angle to the null space [rad]"});
  for (const BiasDirectionRow& d : r.bias_directions) {
    directions.AddRow({d.name, d.observable ? "observable" : "unobservable", FormatG(d.angle_rad, 2)});
  }
  return out + directions.Render();
}

}  // namespace

std::string FormatObservabilityText(const ObservabilityReport& r) {
  std::string out;
  out += "Observability of " + r.scenario + "\n";
  std::string states = "dp, dv, psi";
  for (int id : r.landmark_ids) states += ", dm" + std::to_string(id);
  if (r.landmark_ids.size() > 6) {
    states = "dp, dv, psi, dm for " + std::to_string(r.landmark_ids.size()) + " landmarks";
  }
  out += "  " + std::to_string(r.states) + " error states (" + states + "); camera " + r.camera +
         ", " + std::to_string(r.epochs) + " epochs, " + std::to_string(r.observations) +
         " observations\n";
  if (!r.source.empty()) out += "  states from " + r.source + "\n";
  if (r.never_seen_ids.size() > kListedNeverSeen) {
    out += "  never seen: " + std::to_string(r.never_seen_ids.size()) + " landmarks (" +
           JoinIds({r.never_seen_ids.begin(), r.never_seen_ids.begin() + kListedNeverSeen / 2}) +
           ", ...; --format json lists them)\n";
  } else if (!r.never_seen_ids.empty()) {
    out += "  never seen: landmarks " + JoinIds(r.never_seen_ids) + "\n";
  }
  out += "  rank: null at or below " + FormatG(r.options.rank.relative_tolerance, 2) +
         " x sigma_1 of the column-scaled matrix across a gap of at least " + FormatG(r.options.rank.min_gap, 2) +
         " (weak: below it without one); attitude sign " + ToString(r.options.sign) +
         "; PWCS transition " + ToString(r.options.transition) + "\n\n";

  if (!r.has_pwcs) {
    out += "Time-varying TOM (true r(t)): rank " + std::to_string(r.time_varying.rank.rank) + " of " +
           std::to_string(r.time_varying.rank.columns) + ", nullity " +
           std::to_string(r.time_varying.rank.nullity()) + ", gap " + Gap(r.time_varying.rank.gap) +
           ", " + ToString(r.time_varying.method) + ", " + std::to_string(r.time_varying.rows) +
           " rows\n  null space:       " + NullSpaceText(r.time_varying) +
           "\n  observable modes: " + ModesText(r.time_varying) +
           "\n(no PWCS analysis: " + r.no_pwcs + ")\n";
    return out + BiasText(r);
  }
  out += "PWCS local observability per segment (r frozen at the segment start; segments: " + r.segments_source +
         ")\n";
  TextTable segments({"seg", "start [s]", "duration [s]", "f_n [m/s^2]", "seen", "states", "rank",
                      "nullity", "gap"});
  for (const SegmentLom& s : r.segments) {
    segments.AddRow({std::to_string(s.index), FormatG(s.start_s, 6), FormatG(s.duration_s, 6),
                     Vector(s.f_n), s.seen_ids.size() > 8 ? std::to_string(s.seen_ids.size()) + " landmarks" : JoinIds(s.seen_ids), std::to_string(s.lom.rank.columns),
                     std::to_string(s.lom.rank.rank), std::to_string(s.lom.rank.nullity()),
                     Gap(s.lom.rank.gap)});
  }
  out += segments.Render() + "\n";

  TextTable toms({"", "PWCS TOM (paper)", "time-varying TOM (true r(t))"});
  const auto rank_text = [](const SubspaceAnalysis& a) {
    return std::to_string(a.rank.rank) + " of " + std::to_string(a.rank.columns);
  };
  toms.AddRow({"rank", rank_text(r.pwcs), rank_text(r.time_varying)});
  toms.AddRow({"nullity", std::to_string(r.pwcs.rank.nullity()),
               std::to_string(r.time_varying.rank.nullity())});
  toms.AddRow({"gap", Gap(r.pwcs.rank.gap), Gap(r.time_varying.rank.gap)});
  if (r.pwcs.rank.weak + r.time_varying.rank.weak > 0) {
    toms.AddRow({"weak (under the tolerance, no gap of " + FormatG(r.options.rank.min_gap, 1) + ")",
                 std::to_string(r.pwcs.rank.weak), std::to_string(r.time_varying.rank.weak)});
  }
  toms.AddRow({"method", ToString(r.pwcs.method) + ", " + std::to_string(r.pwcs.rows) + " rows",
               ToString(r.time_varying.method) + ", " + std::to_string(r.time_varying.rows) + " rows"});
  out += toms.Render() + "\n";
  out += "Null space\n  PWCS:          " + NullSpaceText(r.pwcs) +
         "\n  time-varying:  " + NullSpaceText(r.time_varying) + "\n\n";
  out += "Observable modes\n  PWCS:          " + ModesText(r.pwcs) +
         "\n  time-varying:  " + ModesText(r.time_varying) + "\n\n";

  TextTable gauges({"gauge", "PWCS", "time-varying", ""});
  for (const GaugeRow& g : r.gauges) {
    gauges.AddRow({g.name, g.pwcs_observable ? "observable" : "unobservable",
                   g.time_varying_observable ? "observable" : "unobservable",
                   g.pwcs_observable != g.time_varying_observable ? "<- differs" : ""});
  }
  out += gauges.Render() + "\n";
  out += "Where the analyses disagree\n";
  if (r.disagreements.empty()) {
    out += "  nowhere: both null spaces agree (largest principal angle " +
           FormatG(r.null_space_angle_rad, 2) + " rad)\n";
  }
  for (const std::string& d : r.disagreements) out += "  " + d + "\n";
  return out + BiasText(r);
}

nlohmann::ordered_json ObservabilityJson(const ObservabilityReport& r) {
  nlohmann::ordered_json j;
  j["scenario"] = r.scenario;
  if (!r.source.empty()) j["source"] = r.source;
  j["states"] = r.states;
  j["landmarks"] = r.landmark_ids;
  j["never_seen"] = r.never_seen_ids;
  j["camera"] = r.camera;
  j["epochs"] = r.epochs;
  j["observations"] = r.observations;
  j["options"] = {{"sign", ToString(r.options.sign)},
                  {"transition", ToString(r.options.transition)},
                  {"relative_tolerance", r.options.rank.relative_tolerance},
                  {"angle_tolerance_rad", r.options.angle_tolerance_rad}};
  j["pwcs"] = r.has_pwcs ? SubspaceJson(r.pwcs) : nlohmann::ordered_json{{"skipped", r.no_pwcs}};
  nlohmann::ordered_json segments = nlohmann::ordered_json::array();
  for (const SegmentLom& s : r.segments) {
    nlohmann::ordered_json js = SubspaceJson(s.lom);
    js["index"] = s.index;
    js["start_s"] = s.start_s;
    js["duration_s"] = s.duration_s;
    js["specific_force"] = {s.f_n.x(), s.f_n.y(), s.f_n.z()};
    js["seen"] = s.seen_ids;
    segments.push_back(js);
  }
  if (r.has_pwcs) {
    j["pwcs"]["segments_source"] = r.segments_source;
    j["pwcs"]["segments"] = segments;
  }
  j["time_varying"] = SubspaceJson(r.time_varying);
  nlohmann::ordered_json gauges = nlohmann::ordered_json::array();
  for (const GaugeRow& g : r.gauges) {
    nlohmann::ordered_json jg = {{"name", g.name}};
    if (r.has_pwcs) jg["pwcs"] = g.pwcs_observable ? "observable" : "unobservable";
    jg["time_varying"] = g.time_varying_observable ? "observable" : "unobservable";
    if (r.has_pwcs) jg["pwcs_angle_rad"] = g.pwcs_angle_rad;
    jg["time_varying_angle_rad"] = g.time_varying_angle_rad;
    gauges.push_back(jg);
  }
  j["gauges"] = gauges;
  if (r.has_pwcs) j["null_space_max_principal_angle_rad"] = r.null_space_angle_rad;
  j["disagreements"] = r.disagreements;
  if (r.has_biases) {
    nlohmann::ordered_json biased = SubspaceJson(r.biased);
    nlohmann::ordered_json directions = nlohmann::ordered_json::array();
    for (const BiasDirectionRow& d : r.bias_directions) {
      directions.push_back({{"name", d.name},
                            {"time_varying", d.observable ? "observable" : "unobservable"},
                            {"angle_rad", d.angle_rad}});
    }
    biased["directions"] = directions;
    j["with_biases"] = biased;
  }
  j["elapsed_s"] = r.elapsed_s;
  return j;
}

}  // namespace obslam
