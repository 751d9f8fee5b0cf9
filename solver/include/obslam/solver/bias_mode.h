#ifndef OBSLAM_SOLVER_BIAS_MODE_H_
#define OBSLAM_SOLVER_BIAS_MODE_H_

// How an estimator (the batch smoother, the EKF) models the IMU biases, and
// the one rule that resolves `--biases auto`.

#include <optional>
#include <string>
#include <string_view>

#include "obslam/core/scenario.h"
#include "obslam/core/status.h"

namespace obslam {

enum class BiasMode {
  kNone,        // held at dataset.yaml's estimate (zero if absent)
  kConstant,    // estimated, constant over the flight (with bias_prior)
  kRandomWalk,  // estimated, a random walk with imu.*_bias_random_walk
};
std::string ToString(BiasMode mode);
bool FromString(std::string_view text, BiasMode* mode);

// The requested mode; none requested (`--biases auto`): kRandomWalk when the
// IMU model has both bias random walks, else kNone. A requested kRandomWalk
// without them is an error naming the dataset.yaml keys.
StatusOr<BiasMode> ResolveBiasMode(const std::optional<BiasMode>& requested, const ImuSpec& imu);

}  // namespace obslam

#endif  // OBSLAM_SOLVER_BIAS_MODE_H_
