#include "obslam/report/noise_scales.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "obslam/core/message_text.h"

namespace obslam {

namespace {
// refine's summary.json is a few kilobytes; anything far larger is not one.
constexpr std::streamoff kMaxSummaryBytes = 16 << 20;
}  // namespace

StatusOr<NoiseScales> ReadNoiseScales(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return Status::Error(path + ": cannot read (is it the output folder of `obslam refine`?)");
  if (in.tellg() > kMaxSummaryBytes) return Status::Error(path + ": too large for refine's summary.json");
  in.seekg(0);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return Status::Error(path + ": not a JSON object");
  const auto estimator = j.find("estimator");
  if (estimator == j.end() || !estimator->is_string() || estimator->get<std::string>() != "batch") {
    return Status::Error(path + ": estimator: not refine's summary (expected \"batch\", got " +
                         QuoteForMessage(estimator == j.end() ? std::string("nothing") : estimator->dump()) + ")");
  }
  const auto noise = j.find("noise");
  if (noise == j.end() || !noise->is_object() || !noise->contains("sigma_scale") ||
      !(*noise)["sigma_scale"].is_object()) {
    return Status::Error(path + ": noise.sigma_scale: missing (refine ran with --noise_model stated, or did not "
                         "converge): nothing to weight by");
  }
  NoiseScales scales;
  for (const auto& [key, value] : (*noise)["sigma_scale"].items()) {
    NoiseGroup group;
    if (!FromString(key, &group)) {
      return Status::Error(path + ": noise.sigma_scale." + CutForMessage(key) + ": not a noise group");
    }
    if (!value.is_number() || !std::isfinite(value.get<double>()) || !(value.get<double>() > 0.0)) {
      return Status::Error(path + ": noise.sigma_scale." + key + ": must be a positive finite number, got " +
                           CutForMessage(value.dump()));
    }
    scales.push_back({group, value.get<double>()});
  }
  return scales;
}

}  // namespace obslam
