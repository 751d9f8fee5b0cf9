#ifndef OBSLAM_DIAGNOSTICS_DATASET_GAUGES_H_
#define OBSLAM_DIAGNOSTICS_DATASET_GAUGES_H_

// The gauge analysis of a dataset (`obslam gauge`): the smoother's problem
// built from it, solved first when linearised at the solution, analysed by
// gauge_analysis.h with the map's landmarks that no factor sees (and that are
// not surveyed) listed as free — except for pixel tracks, whose landmarks are
// the triangulated tracks.

#include "obslam/core/dataset.h"
#include "obslam/core/status.h"
#include "obslam/diagnostics/gauge_analysis.h"
#include "obslam/solver/smoother_options.h"

namespace obslam {

enum class Linearization { kSolution, kInitial };
std::string ToString(Linearization at);
bool FromString(std::string_view text, Linearization* at);

// Errors: a dataset the smoother cannot use, a solve that does not converge
// ("the solve did not converge (...)"), a failed null space. The report's
// warnings: the solve's, and what the problem leaves out of the pixel tracks
// (pixel_track_warnings.h).
StatusOr<GaugeReport> AnalyzeDatasetGauges(const Dataset& dataset, const SmootherOptions& smoother,
                                           GaugeOptions options, Linearization at);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_DATASET_GAUGES_H_
