#ifndef OBSLAM_EVALUATION_FIGURES_H_
#define OBSLAM_EVALUATION_FIGURES_H_

// The figures of `obslam bench` and `obslam demo`: evaluation/plot_figures.py
// (compiled in) is written next to the CSV files and run with python3 and
// matplotlib (/usr/bin/python3 first, where Debian's python3-matplotlib is),
// drawing DIR/figures/*.png. Without python3 or matplotlib the figures are
// skipped with a message; the CSV files remain the record.

#include <string>

#include "obslam/core/status.h"

namespace obslam::evaluation {

// The text of plot_figures.py.
const std::string& PlotScript();

// Writes DIR/plot_figures.py and runs it on DIR. Ok with `note` saying what
// was drawn or why nothing was (naming `final_dir`, where DIR will be moved
// when DIR is a staging folder); an error only when the script itself fails.
Status DrawFigures(const std::string& dir, const std::string& final_dir, std::string* note);

}  // namespace obslam::evaluation

#endif  // OBSLAM_EVALUATION_FIGURES_H_
