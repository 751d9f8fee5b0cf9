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

Json NullSpaceJson(const JacobianNullSpace& n, const NullSpaceDescription& d, const char* factors) {
  Json j;
  j["factors"] = factors;
  j["rows"] = n.rows;
  j["columns"] = n.columns;
  j["nullity"] = n.nullity();
  j["method"] = ToString(n.method);
  j["sigma_max"] = n.sigma_max;
  j["tolerance"] = n.tolerance;
  j["gap"] = Number(n.gap);
  j["max_residual"] = n.max_residual;
  const Eigen::Index shown = std::min<Eigen::Index>(n.smallest_singular_values.size(), 12);
  j["smallest_singular_values"] =
      std::vector<double>(n.smallest_singular_values.data(), n.smallest_singular_values.data() + shown);
  j["null_space"] = d.gauges;
  j["unexplained"] = d.unexplained;
  j["iterations"] = n.iterations;
  j["seconds"] = n.seconds;
  return j;
}

Json ComparisonJson(const TomComparison& c) {
  Json j;
  j["against"] = c.against;
  j["nullity"] = c.tom_nullity;
  j["rank"] = c.tom_rank;
  j["columns"] = c.tom_columns;
  j["jacobian_nullity"] = c.jacobian_nullity;
  j["max_principal_angle_rad"] = c.max_principal_angle_rad;
  j["null_space"] = c.tom_gauges;
  j["jacobian_null_space"] = c.jacobian_gauges;
  j["differences"] = c.differences;
  j["seconds"] = c.seconds;
  return j;
}

std::string NullSpaceLine(const char* what, const JacobianNullSpace& n, const NullSpaceDescription& d) {
  std::vector<std::string> parts = d.gauges;
  for (const std::string& u : d.unexplained) parts.push_back("unexplained [" + u + "]");
  std::string line = std::string(what) + ": " + std::to_string(n.rows) + " x " + std::to_string(n.columns) +
                     ", nullity " + std::to_string(n.nullity()) + " (" + ToString(n.method);
  if (n.method == NullSpaceMethod::kSparse) line += ", " + std::to_string(n.iterations) + " iterations";
  line += ", gap " + (std::isinf(n.gap) ? std::string("inf") : FormatG(n.gap, 2)) + ", max |J n|/|J| " +
          FormatG(n.max_residual, 2) + ", " + FormatF(n.seconds, 3) + " s)\n    null space: " + Join(parts) + "\n";
  return line;
}

std::string ComparisonLine(const char* what, const TomComparison& c) {
  if (!c.computed) return "";
  std::string line = std::string(what) + ": " + c.against + "\n    nullity " + std::to_string(c.tom_nullity) +
                     " (" + Join(c.tom_gauges) + ") vs the Jacobian's " + std::to_string(c.jacobian_nullity) +
                     " (" + Join(c.jacobian_gauges) + "); largest principal angle " +
                     FormatG(c.max_principal_angle_rad, 2) + " rad\n";
  for (const std::string& d : c.differences) line += "    differs: " + d + "\n";
  return line;
}

std::string StdText(const GaugeEntry& e) {
  if (e.status == GaugeStatus::kFree || e.std < 0.0) return "-";
  if (e.std == 0.0) return "0 (held)";
  return FormatG(e.std, 3) + " " + e.unit;
}

}  // namespace

std::string FormatGaugeText(const GaugeReport& r) {
  std::string out = "Gauge analysis: " + std::to_string(r.keyframes) + " keyframes, " + std::to_string(r.landmarks) +
                    " estimated landmarks";
  if (r.unobserved_landmarks > 0) out += " (+" + std::to_string(r.unobserved_landmarks) + " never observed)";
  out += ", " + std::to_string(r.bias_blocks) + " bias blocks; gauge " + r.gauge_mode + "\n";
  if (!r.held.empty()) out += "  held (no columns): " + Join(r.held) + "\n";
  out += "  " + NullSpaceLine("data Jacobian", r.data, r.data_description);
  out += "  " + NullSpaceLine("posed Jacobian", r.posed, r.posed_description);
  out += "  " + ComparisonLine("TOM match", r.time_varying);
  out += "  " + ComparisonLine("PWCS", r.pwcs);
  out += "  " + ComparisonLine("linear model", r.linear_model);
  out += "\n";
  TextTable table({"gauge", "status", "fixed by", "std", "singular value"});
  for (const GaugeEntry& e : r.gauges) {
    std::string status = ToString(e.status);
    if (e.dimension > 1 && e.free_in_data < e.dimension) {
      status += " (" + std::to_string(e.free_in_data) + " of " + std::to_string(e.dimension) + " axes)";
    }
    table.AddRow({e.name, status, Join(e.fixed_by, "-"), StdText(e),
                  e.singular_value >= 0.0 && e.status != GaugeStatus::kFree && e.fixed_by.front() != "the data (observable)"
                      ? FormatG(e.singular_value, 3)
                      : "-"});
  }
  out += table.Render();
  out += "\n  covariance gauge: " + r.covariance_gauge + "\n";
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
  j["jacobian"] = NullSpaceJson(r.data, r.data_description, "data");
  j["posed"] = NullSpaceJson(r.posed, r.posed_description, "all");
  if (r.time_varying.computed) j["tom_match"] = ComparisonJson(r.time_varying);
  if (r.pwcs.computed) j["pwcs"] = ComparisonJson(r.pwcs);
  if (r.linear_model.computed) j["linear_model"] = ComparisonJson(r.linear_model);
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
  j["elapsed_s"] = r.seconds;
  return j;
}

}  // namespace obslam
