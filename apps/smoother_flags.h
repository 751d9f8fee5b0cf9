#ifndef OBSLAM_APPS_SMOOTHER_FLAGS_H_
#define OBSLAM_APPS_SMOOTHER_FLAGS_H_

// The smoother's options from the flags refine and gauge share
// (--gauge, --biases, --linear_solver, --robust_loss, --landmark_prior,
// --max_iterations, --quiet).

#include <optional>
#include <string>

#include "obslam/solver/smoother_options.h"

namespace obslam::apps {

// False, with a usage message in `error`, on a bad value.
bool SmootherOptionsFromFlags(SmootherOptions* options, std::string* error);

// --biases, which ekf shares: `automatic` for auto, else the mode named.
bool BiasModeFromFlags(std::optional<BiasMode>* mode, std::string* error);

}  // namespace obslam::apps

#endif  // OBSLAM_APPS_SMOOTHER_FLAGS_H_
