#include "obslam/solver/bias_mode.h"

#include "obslam/core/enum_names.h"

namespace obslam {

namespace {
constexpr std::pair<BiasMode, const char*> kBiases[] = {
    {BiasMode::kNone, "none"}, {BiasMode::kConstant, "constant"}, {BiasMode::kRandomWalk, "random_walk"}};
}  // namespace

std::string ToString(BiasMode mode) { return EnumName(mode, kBiases); }
bool FromString(std::string_view text, BiasMode* mode) { return LookupEnumName(text, kBiases, mode); }

StatusOr<BiasMode> ResolveBiasMode(const std::optional<BiasMode>& requested, const ImuSpec& imu) {
  const bool has_random_walk = imu.accel_bias_random_walk > 0.0 && imu.gyro_bias_random_walk > 0.0;
  if (!requested) return has_random_walk ? BiasMode::kRandomWalk : BiasMode::kNone;
  if (requested == BiasMode::kRandomWalk && !has_random_walk) {
    return Status::Error("dataset.yaml: the random-walk bias model needs imu.accel_bias_random_walk and "
                         "imu.gyro_bias_random_walk_deg_s");
  }
  return *requested;
}

}  // namespace obslam
