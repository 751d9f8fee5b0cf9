#include "obslam/diagnostics/gauge_report.h"

#include <cmath>

#include "obslam/core/text_table.h"

namespace obslam {

namespace {

using Json = nlohmann::ordered_json;

std::string Join(const std::vector<std::string>& items, const std::string& empty = "(none)") {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? empty : out;
}

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
std::string Text(double v) { return std::isinf(v) ? std::string("inf") : FormatG(v, 2); }

std::vector<double> Values(const Eigen::VectorXd& v, Eigen::Index at_most = 12) {
  const Eigen::Index shown = std::min<Eigen::Index>(v.size(), at_most);
  return std::vector<double>(v.data(), v.data() + shown);
}

Json WeakJson(const std::vector<WeakDirection>& weak, bool with_std) {
  Json out = Json::array();
  for (const WeakDirection& w : weak) {
    Json j;
    j["direction"] = w.name;
    j["singular_value"] = w.singular_value;
    if (with_std) j["std"] = Number(w.std);
    out.push_back(std::move(j));
  }
  return out;
}

Json DataJson(const JacobianNullSpace& n, const NullSpaceDescription& d, const std::vector<WeakDirection>& weak) {
  Json j;
  j["factors"] = "data";
  j["rows"] = n.rows;
  j["columns"] = n.columns;
  j["nullity"] = n.nullity();
  j["method"] = ToString(n.method);
  j["sigma_max"] = n.sigma_max;
  j["tolerance"] = n.tolerance;
  j["gap"] = Number(n.gap);
  j["max_residual"] = n.max_residual;
  j["smallest_singular_values"] = Values(n.smallest_singular_values);
  j["null_space"] = d.gauges;
  j["unexplained"] = d.unexplained;
  j["weak"] = WeakJson(weak, false);
  j["iterations"] = n.iterations;
  j["seconds"] = n.seconds;
  return j;
}

Json PosedJson(const PosedNullSpace& n, const NullSpaceDescription& d, double seconds) {
  Json j;
  j["factors"] = "all: the data null space against the factors beyond the data and the held directions";
  j["rows"] = n.rows;
  j["columns"] = n.columns;
  j["nullity"] = n.nullity();
  j["data_nullity"] = n.data_nullity;
  j["held"] = n.held;
  j["singular_values"] = Values(n.singular_values, n.singular_values.size());
  j["tolerance"] = n.tolerance;
  j["gap"] = Number(n.gap);
  j["null_space"] = d.gauges;
  j["unexplained"] = d.unexplained;
  j["weak"] = WeakJson(n.weak, true);
  j["seconds"] = seconds;
  return j;
}

Json ComparisonJson(const TomComparison& c) {
  Json j;
  j["against"] = c.against;
  j["nullity"] = c.tom_nullity;
  j["rank"] = c.tom_rank;
  j["weak"] = c.tom_weak;
  j["columns"] = c.tom_columns;
  j["gap"] = Number(c.tom_gap);
  j["jacobian_nullity"] = c.jacobian_nullity;
  j["max_principal_angle_rad"] = c.max_principal_angle_rad;
  j["agree"] = c.agree;
  j["agree_exact"] = c.agree_exact;
  if (c.near_tolerance.count > 0) {
    Json n;
    n["in"] = c.near_tolerance.in;
    n["count"] = c.near_tolerance.count;
    n["singular_values"] = std::vector<double>(c.near_tolerance.singular_values.data(),
                                               c.near_tolerance.singular_values.data() +
                                                   c.near_tolerance.singular_values.size());
    n["gap"] = Number(c.near_tolerance.gap);
    j["near_tolerance"] = n;
  }
  j["null_space"] = c.tom_description.gauges;
  j["unexplained"] = c.tom_description.unexplained;
  j["jacobian_null_space"] = c.jacobian_description.gauges;
  j["jacobian_unexplained"] = c.jacobian_description.unexplained;
  j["differences"] = c.differences;
  if (!c.segments.empty()) j["segments"] = c.segments;
  j["seconds"] = c.seconds;
  return j;
}

std::string WeakLines(const std::vector<WeakDirection>& weak, bool with_std) {
  std::string out;
  for (const WeakDirection& w : weak) {
    out += "    weak (under the tolerance, no gap): " + w.name + ", singular value " + FormatG(w.singular_value, 3);
    if (with_std) out += ", implied std " + Text(w.std);
    out += "\n";
  }
  return out;
}

std::string DataLine(const JacobianNullSpace& n, const NullSpaceDescription& d, const std::vector<WeakDirection>& weak) {
  std::string line = "data Jacobian: " + std::to_string(n.rows) + " x " + std::to_string(n.columns) + ", nullity " +
                     std::to_string(n.nullity()) + " (" + ToString(n.method);
  if (n.method == NullSpaceMethod::kSparse) line += ", " + std::to_string(n.iterations) + " iterations";
  line += ", gap " + Text(n.gap) + ", max |J n|/|J| " + FormatG(n.max_residual, 2) + ", " + FormatF(n.seconds, 3) +
          " s)\n    null space: " + d.Text() + "\n";
  return line + WeakLines(weak, false);
}

std::string PosedLine(const PosedNullSpace& n, const NullSpaceDescription& d) {
  std::string values;
  for (Eigen::Index i = 0; i < n.singular_values.size(); ++i) values += (i ? ", " : "") + FormatG(n.singular_values[i], 3);
  std::string line = "posed: the factors beyond the data (" + std::to_string(n.rows) + " rows)";
  if (n.held > 0) line += " and " + std::to_string(n.held) + " held directions";
  line += " on the data null space: singular values [" + values + "], nullity " + std::to_string(n.nullity()) +
          " (gap " + Text(n.gap) + ")\n    null space: " + d.Text() + "\n";
  return line + WeakLines(n.weak, true);
}

// "near the tolerance: the Jacobian's 2 further null directions ..."
std::string NearToleranceText(const TomComparison::NearTolerance& n) {
  std::string values;
  for (Eigen::Index i = 0; i < n.singular_values.size(); ++i) {
    values += (i == 0 ? "" : i + 1 == n.singular_values.size() ? " and " : ", ") + FormatG(n.singular_values[i], 2);
  }
  return "near the tolerance: " + n.in + "'s " + std::to_string(n.count) + " further null direction" +
         (n.count == 1 ? "" : "s") + ", at " + values + " x sigma_1, stand " + FormatG(n.gap, 2) +
         " above its exact ones: weakly observable at this estimate, null by the rank tolerance only";
}

// Indented, or empty when the comparison was not asked for.
std::string ComparisonLine(const char* what, const TomComparison& c) {
  if (!c.computed) return c.skipped.empty() ? "" : "  " + std::string(what) + ": not compared (" + c.skipped + ")\n";
  std::string line = "  " + std::string(what) + ": " + c.against + "\n";
  if (!c.segments.empty()) line += "    " + c.segments + "\n";
  line += "    nullity " + std::to_string(c.tom_nullity) + " (" + c.tom_description.Text() + ") vs the Jacobian's " +
          std::to_string(c.jacobian_nullity) + " (" + c.jacobian_description.Text() + "); largest principal angle " +
          FormatG(c.max_principal_angle_rad, 2) + " rad: " +
          (c.agree         ? "agree"
           : c.agree_exact ? "the exact null spaces agree"
                           : "differ (agreement needs equal nullity and an angle under " +
                                 FormatG(kSubspacesAgreeRad, 1) + " rad)") +
          "\n";
  if (c.near_tolerance.count > 0) line += "    " + NearToleranceText(c.near_tolerance) + "\n";
  for (const std::string& d : c.differences) line += "    differs: " + d + "\n";
  return line;
}

std::string StdText(const GaugeEntry& e) {
  if (e.status == GaugeStatus::kFree || e.std < 0.0) return "-";
  if (e.std == 0.0) return "0 (held)";
  return FormatG(e.std, 3) + (e.unit == "1" ? std::string() : " " + e.unit);  // (scale: relative)
}

}  // namespace

std::string FormatGaugeText(const GaugeReport& r) {
  std::string out = "Gauge analysis: " + std::to_string(r.keyframes) + " keyframes, " + std::to_string(r.landmarks) +
                    " estimated landmarks";
  if (r.unobserved_landmarks > 0) out += " (+" + std::to_string(r.unobserved_landmarks) + " never observed)";
  out += ", " + std::to_string(r.bias_blocks) + " bias blocks; gauge " + r.gauge_mode + "\n";
  if (!r.held.empty()) out += "  held (no columns): " + Join(r.held) + "\n";
  out += "  rank rule: null at or below " + FormatG(r.data.tolerance > 0 ? r.data.tolerance / r.data.sigma_max : 0, 2) +
         " x the largest singular value of the (column-scaled) matrix, across a gap of at least " +
         FormatG(r.min_gap, 2) + "; under the tolerance without a gap: weak\n";
  out += "  " + DataLine(r.data, r.data_description, r.data_weak);
  out += "  " + PosedLine(r.posed, r.posed_description);
  out += ComparisonLine("TOM match", r.time_varying);
  out += ComparisonLine("TOM match with biases", r.time_varying_biases);
  out += ComparisonLine("PWCS", r.pwcs);
  out += ComparisonLine("linear model", r.linear_model);
  out += "\n";
  TextTable table({"gauge", "status", "fixed by", "std", "singular value"});
  for (const GaugeEntry& e : r.gauges) {
    std::string status = ToString(e.status);
    if (e.dimension > 1 && e.free_in_data < e.dimension) {
      status += " (" + std::to_string(e.free_in_data) + " of " + std::to_string(e.dimension) + " axes)";
    }
    const bool shows_value = e.singular_value >= 0.0 && e.status != GaugeStatus::kFree && e.std > 0.0;
    table.AddRow({e.name, status, Join(e.fixed_by, "-"), StdText(e), shows_value ? FormatG(e.singular_value, 3) : "-"});
  }
  out += table.Render();
  out += "\n  covariance gauge: " + r.covariance_gauge + "\n";
  for (const std::string& w : r.warnings) out += "  warning: " + w + "\n";
  out += "  elapsed " + FormatF(r.seconds, 2) + " s\n";
  return out;
}

Json GaugeJson(const GaugeReport& r) {
  Json j;
  j["gauge_mode"] = r.gauge_mode;
  j["covariance_gauge"] = r.covariance_gauge;
  j["keyframes"] = r.keyframes;
  j["landmarks"] = r.landmarks;
  j["unobserved_landmarks"] = r.unobserved_landmarks;
  j["bias_blocks"] = r.bias_blocks;
  j["held"] = r.held;
  j["min_gap"] = r.min_gap;
  j["jacobian"] = DataJson(r.data, r.data_description, r.data_weak);
  j["posed"] = PosedJson(r.posed, r.posed_description, r.posed_seconds);
  if (r.time_varying.computed) j["tom_match"] = ComparisonJson(r.time_varying);
  if (r.time_varying_biases.computed) j["tom_match_biases"] = ComparisonJson(r.time_varying_biases);
  if (r.pwcs.computed) j["pwcs"] = ComparisonJson(r.pwcs);
  if (r.linear_model.computed) j["linear_model"] = ComparisonJson(r.linear_model);
  if (!r.pwcs.skipped.empty()) j["pwcs"] = {{"skipped", r.pwcs.skipped}};
  if (!r.linear_model.skipped.empty()) j["linear_model"] = {{"skipped", r.linear_model.skipped}};
  Json gauges = Json::array();
  for (const GaugeEntry& e : r.gauges) {
    Json g;
    g["name"] = e.name;
    g["status"] = ToString(e.status);
    g["fixed_by"] = e.fixed_by;
    g["free_in_data"] = e.free_in_data;
    g["free_as_posed"] = e.free_as_posed;
    g["singular_value"] = e.singular_value >= 0.0 ? Json(e.singular_value) : Json(nullptr);
    g["std"] = e.std >= 0.0 ? Number(e.std) : Json(nullptr);
    g["unit"] = e.unit;
    gauges.push_back(std::move(g));
  }
  j["gauges"] = std::move(gauges);
  j["warnings"] = r.warnings;
  j["elapsed_s"] = r.seconds;
  return j;
}

}  // namespace obslam
