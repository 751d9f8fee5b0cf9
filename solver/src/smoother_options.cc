#include "obslam/solver/smoother_options.h"

#include "obslam/core/enum_names.h"

namespace obslam {

namespace {
constexpr std::pair<GaugeMode, const char*> kGauges[] = {
    {GaugeMode::kPrior, "prior"}, {GaugeMode::kFixed, "fixed"}, {GaugeMode::kFree, "free"}};
constexpr std::pair<LinearSolver, const char*> kSolvers[] = {
    {LinearSolver::kAuto, "auto"}, {LinearSolver::kSparseSchur, "sparse_schur"}, {LinearSolver::kSparseNormalCholesky, "sparse_normal_cholesky"}};
constexpr std::pair<RobustLoss, const char*> kLosses[] = {
    {RobustLoss::kNone, "none"}, {RobustLoss::kHuber, "huber"}, {RobustLoss::kCauchy, "cauchy"}};
constexpr std::pair<PixelLandmarks, const char*> kPixelLandmarks[] = {
    {PixelLandmarks::kXyz, "xyz"}, {PixelLandmarks::kInverseDepth, "inverse_depth"}};
constexpr std::pair<SmootherInitialization, const char*> kInitializations[] = {
    {SmootherInitialization::kNone, "none"},
    {SmootherInitialization::kWindows, "windows"},
    {SmootherInitialization::kFilter, "filter"}};
}  // namespace

std::string ToString(GaugeMode mode) { return EnumName(mode, kGauges); }
bool FromString(std::string_view text, GaugeMode* mode) { return LookupEnumName(text, kGauges, mode); }
std::string ToString(LinearSolver solver) { return EnumName(solver, kSolvers); }
bool FromString(std::string_view text, LinearSolver* solver) { return LookupEnumName(text, kSolvers, solver); }
std::string ToString(RobustLoss loss) { return EnumName(loss, kLosses); }
bool FromString(std::string_view text, RobustLoss* loss) { return LookupEnumName(text, kLosses, loss); }
std::string ToString(PixelLandmarks landmarks) { return EnumName(landmarks, kPixelLandmarks); }
bool FromString(std::string_view text, PixelLandmarks* landmarks) {
  return LookupEnumName(text, kPixelLandmarks, landmarks);
}
std::string ToString(SmootherInitialization initialization) { return EnumName(initialization, kInitializations); }
bool FromString(std::string_view text, SmootherInitialization* initialization) {
  return LookupEnumName(text, kInitializations, initialization);
}

}  // namespace obslam
