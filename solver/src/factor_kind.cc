#include "obslam/solver/factor_kind.h"

namespace obslam {

const std::vector<BlockRole>& BlockRoles(FactorKind kind) {
  using R = BlockRole;
  static const std::vector<BlockRole> kImuRoles = {R::kNavState, R::kNavState, R::kBias};
  static const std::vector<BlockRole> kBiasPair = {R::kBias, R::kBias};
  static const std::vector<BlockRole> kBias = {R::kBias};
  static const std::vector<BlockRole> kObservation = {R::kNavState, R::kLandmark};
  static const std::vector<BlockRole> kPropagated = {R::kNavState, R::kBias, R::kLandmark};
  static const std::vector<BlockRole> kState = {R::kNavState};
  static const std::vector<BlockRole> kKnown = {R::kNavState, R::kSurveyedLandmark};
  static const std::vector<BlockRole> kLandmarkOnly = {R::kLandmark};
  switch (kind) {
    case FactorKind::kImu:
      return kImuRoles;
    case FactorKind::kBiasRandomWalk:
      return kBiasPair;
    case FactorKind::kBiasPrior:
      return kBias;
    case FactorKind::kLandmark:
      return kObservation;
    case FactorKind::kPropagatedObservation:
      return kPropagated;
    case FactorKind::kStatePrior:
    case FactorKind::kPositionFix:
      return kState;
    case FactorKind::kKnownLandmark:
      return kKnown;
    case FactorKind::kLandmarkPrior:
      return kLandmarkOnly;
  }
  return kState;
}

bool MovedByGauge(BlockRole role) { return role == BlockRole::kNavState || role == BlockRole::kLandmark; }

bool IsAbsolute(FactorKind kind) {
  switch (kind) {
    case FactorKind::kStatePrior:
    case FactorKind::kPositionFix:
    case FactorKind::kKnownLandmark:
    case FactorKind::kLandmarkPrior:
      return true;
    case FactorKind::kImu:
    case FactorKind::kBiasRandomWalk:
    case FactorKind::kBiasPrior:
    case FactorKind::kLandmark:
    case FactorKind::kPropagatedObservation:
      return false;
  }
  return false;
}

bool IsData(FactorKind kind) {
  return kind == FactorKind::kImu || kind == FactorKind::kBiasRandomWalk || kind == FactorKind::kLandmark ||
         kind == FactorKind::kPropagatedObservation;
}

std::string ToString(FactorKind kind) {
  switch (kind) {
    case FactorKind::kImu:
      return "the IMU factors";
    case FactorKind::kBiasRandomWalk:
      return "the bias random walk";
    case FactorKind::kBiasPrior:
      return "the bias prior";
    case FactorKind::kLandmark:
      return "the landmark observations";
    case FactorKind::kPropagatedObservation:
      return "the observations between keyframes";
    case FactorKind::kStatePrior:
      return "the first-state prior";
    case FactorKind::kPositionFix:
      return "the position fixes";
    case FactorKind::kKnownLandmark:
      return "the surveyed landmarks";
    case FactorKind::kLandmarkPrior:
      return "the landmark priors";
  }
  return "?";
}

}  // namespace obslam
