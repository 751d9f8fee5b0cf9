#include "obslam/solver/smoother_options.h"

namespace obslam {

namespace {
template <typename Enum, std::size_t N>
bool Lookup(std::string_view text, const std::pair<Enum, const char*> (&names)[N], Enum* out) {
  for (const auto& [value, name] : names) {
    if (text == name) {
      *out = value;
      return true;
    }
  }
  return false;
}
template <typename Enum, std::size_t N>
std::string Name(Enum value, const std::pair<Enum, const char*> (&names)[N]) {
  for (const auto& [v, name] : names) {
    if (v == value) return name;
  }
  return "?";
}

constexpr std::pair<GaugeMode, const char*> kGauges[] = {
    {GaugeMode::kPrior, "prior"}, {GaugeMode::kFixed, "fixed"}, {GaugeMode::kFree, "free"}};
constexpr std::pair<BiasMode, const char*> kBiases[] = {
    {BiasMode::kNone, "none"}, {BiasMode::kConstant, "constant"}, {BiasMode::kRandomWalk, "random_walk"}};
constexpr std::pair<LinearSolver, const char*> kSolvers[] = {
    {LinearSolver::kAuto, "auto"}, {LinearSolver::kSparseSchur, "sparse_schur"}, {LinearSolver::kSparseNormalCholesky, "sparse_normal_cholesky"}};
}  // namespace

std::string ToString(GaugeMode mode) { return Name(mode, kGauges); }
bool FromString(std::string_view text, GaugeMode* mode) { return Lookup(text, kGauges, mode); }
std::string ToString(BiasMode mode) { return Name(mode, kBiases); }
bool FromString(std::string_view text, BiasMode* mode) { return Lookup(text, kBiases, mode); }
std::string ToString(LinearSolver solver) { return Name(solver, kSolvers); }
bool FromString(std::string_view text, LinearSolver* solver) { return Lookup(text, kSolvers, solver); }

}  // namespace obslam
