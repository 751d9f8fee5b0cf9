#ifndef OBSLAM_EVALUATION_PAPER_REPRODUCTION_H_
#define OBSLAM_EVALUATION_PAPER_REPRODUCTION_H_

// The paper's Section-6 figures (Figs. 2-9) for several estimators on one
// dataset: the covariance simulation (the EKF linearised about the truth, what
// the paper plots), the same with r = m - p frozen over segments as the
// paper's PWCS analysis does (where its yaw gains spurious information), the
// standard EKF, the FEJ-EKF, the invariant EKF and the batch smoother's
// marginals, each as
// standard deviations over the camera epochs of
//   position, velocity (m, m/s; nav frame ENU),
//   roll, pitch, yaw errors (rad; -M psi, so3.h's RpyJacobianOfNavRotation),
//   feature 1 and feature 2 (m),
//   feature 2 relative to the vehicle, m_2 - p (Fig. 8), and
//   the baseline between the features, m_2 - m_1 (Fig. 9),
// the relative ones from the cross-covariances (the EKF's joint covariance;
// the smoother's Cov(x_k, m_l) by solves with its factor). A feature's entries
// are NaN before it enters the estimate.
//
// Files (WritePaperCsv):
//   paper_std.csv           t [s], estimator, then the 21 standard deviations
//   paper_trajectories.csv  t [s], source (truth, ins, ekf, fej_ekf,
//                           invariant_ekf, batch), x, y, z [m]

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "obslam/core/dataset.h"
#include "obslam/core/status.h"
#include "obslam/core/time.h"

namespace obslam::evaluation {

struct EpochUncertainty {
  Eigen::Matrix<double, 9, 1> vehicle_std;  // dp (3), dv (3), roll, pitch, yaw
  Eigen::Vector3d feature1_std, feature2_std, feature2_relative_std, baseline_std;
};

struct EstimatorSeries {
  // "covariance_simulation", "covariance_simulation_pwcs", "ekf", "fej_ekf",
  // "invariant_ekf", "batch"
  std::string name;
  std::vector<TimeNs> t_ns;
  std::vector<NavState> states;
  std::vector<EpochUncertainty> uncertainty;
  nlohmann::ordered_json summary;  // the estimator's own summary (summary.json of refine / ekf)
};

struct PaperReproduction {
  std::vector<EstimatorSeries> estimators;
  // Fig. 2: the true and the INS-alone trajectories, at the IMU samples.
  std::vector<TimeNs> truth_t_ns;
  std::vector<Eigen::Vector3d> truth_p_n, ins_p_n;
};

struct PaperReproductionOptions {
  int feature1_id = 1;
  int feature2_id = 2;
  double pwcs_segment_s = 50.0;  // the paper's segments
  int num_threads = 2;
};

// Needs ground truth (groundtruth.csv or .tum) and landmarks.csv.
StatusOr<PaperReproduction> ReproducePaperFigures(const Dataset& dataset, const PaperReproductionOptions& options);

Status WritePaperCsv(const std::string& dir, const PaperReproduction& reproduction);

}  // namespace obslam::evaluation

#endif  // OBSLAM_EVALUATION_PAPER_REPRODUCTION_H_
