#include "obslam/solver/smoother_options.h"

#include "obslam/core/enum_names.h"

namespace obslam {

namespace {
constexpr std::pair<GaugeMode, const char*> kGauges[] = {
    {GaugeMode::kPrior, "prior"}, {GaugeMode::kFixed, "fixed"}, {GaugeMode::kFree, "free"}};
constexpr std::pair<LinearSolver, const char*> kSolvers[] = {
    {LinearSolver::kAuto, "auto"}, {LinearSolver::kSparseSchur, "sparse_schur"}, {LinearSolver::kSparseNormalCholesky, "sparse_normal_cholesky"}};
}  // namespace

std::string ToString(GaugeMode mode) { return EnumName(mode, kGauges); }
bool FromString(std::string_view text, GaugeMode* mode) { return LookupEnumName(text, kGauges, mode); }
std::string ToString(LinearSolver solver) { return EnumName(solver, kSolvers); }
bool FromString(std::string_view text, LinearSolver* solver) { return LookupEnumName(text, kSolvers, solver); }

}  // namespace obslam
