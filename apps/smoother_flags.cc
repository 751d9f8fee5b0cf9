#include "smoother_flags.h"

#include "flags.h"
#include "obslam/core/message_text.h"

namespace obslam::apps {

bool BiasModeFromFlags(std::optional<BiasMode>* mode, std::string* error) {
  mode->reset();
  if (FLAGS_biases == "auto") return true;
  if (!FromString(FLAGS_biases, &mode->emplace())) {
    *error = "--biases must be auto, none, constant or random_walk, got " + QuoteForMessage(FLAGS_biases);
    return false;
  }
  return true;
}

bool SmootherOptionsFromFlags(SmootherOptions* o, std::string* error) {
  if (!FromString(FLAGS_gauge, &o->gauge)) {
    *error = "--gauge must be prior, fixed or free, got " + QuoteForMessage(FLAGS_gauge);
    return false;
  }
  if (!BiasModeFromFlags(&o->biases, error)) return false;
  if (!FromString(FLAGS_linear_solver, &o->linear_solver)) {
    *error = "--linear_solver must be auto, sparse_schur or sparse_normal_cholesky";
    return false;
  }
  if (!FromString(FLAGS_pixel_landmarks, &o->pixel_landmarks)) {
    *error = "--pixel_landmarks must be inverse_depth or xyz, got " + QuoteForMessage(FLAGS_pixel_landmarks);
    return false;
  }
  if (!FromString(FLAGS_robust_loss, &o->robust_loss)) {
    *error = "--robust_loss must be none, huber or cauchy, got " + QuoteForMessage(FLAGS_robust_loss);
    return false;
  }
  o->keyframe_interval_s = FLAGS_keyframe_interval;
  o->landmark_prior = FLAGS_landmark_prior;
  o->max_iterations = FLAGS_max_iterations;
  o->num_threads = FLAGS_threads;
  o->progress = !FLAGS_quiet;
  return true;
}


}  // namespace obslam::apps
