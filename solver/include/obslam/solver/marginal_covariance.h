#ifndef OBSLAM_SOLVER_MARGINAL_COVARIANCE_H_
#define OBSLAM_SOLVER_MARGINAL_COVARIANCE_H_

// Marginal covariances of every keyframe state, bias block and landmark at the
// smoother's solution: blocks of H^{-1}, H = J^T J in the tangent coordinates
// of the nav-state manifold (dp, dv, psi) — the same coordinates as the
// observability matrices.
//
// H is inverted in the solve form of the problem (solve_form.h), where the
// gauge is either held or an explicit 4-dim block g seen by the absolute
// factors, so that the inverse is well conditioned whatever fixes the gauge,
// and then mapped by one linear map to the covariance gauge:
//   g      x = G(g) x_shape: Cov(x_i) = [I B_i] Cov(x_shape_i, g) [I B_i]^T,
//          B_i = GaugeTangent(x_i) (yaw_translation.h): the covariance of the
//          problem as posed (prior gauge; any gauge with absolute factors);
//   unfixed the gauge directions N nothing fixes (all four in the free gauge
//          without absolute factors; yaw about a single surveyed landmark):
//          P S P, P the projector orthogonal to N at the solution: the
//          minimum-norm covariance, no variance along N;
//   fixed  the first position and yaw are held: their variance is zero.
// The information A is factored with unit columns (D A D). When a long
// flight's weakest directions (heading and altitude drift along the track)
// carry less information than double precision resolves against the stiff
// IMU factors, A does not factor; the smallest shift D A D + beta I,
// beta in {1e-15, ..., 1e-12}, that does is used and reported (shift, note):
// the variances along directions with less information than beta are then
// capped, lower bounds. A problem singular beyond that (a direction nothing
// fixes) fails with a message naming the parameter.

#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "obslam/core/status.h"
#include "obslam/solver/noise_consistency.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam {

struct MarginalCovariances {
  std::vector<Eigen::Matrix<double, 9, 9>> states;     // per keyframe, (dp, dv, psi)
  std::vector<Eigen::Matrix<double, 6, 6>> biases;     // per bias block (zero when held)
  std::vector<Eigen::Matrix3d> landmarks;              // per landmark (zero when surveyed)
  // With CrossCovarianceOptions::cross_landmarks {l_0, l_1, ...}:
  // state_landmark[i][k] = Cov(x_k, m_{l_i}) (9 x 3), and landmark_landmark
  // the joint covariance of those landmarks (3 x 3 blocks in that order).
  std::vector<std::vector<Eigen::Matrix<double, 9, 3>>> state_landmark;
  Eigen::MatrixXd landmark_landmark;
  std::string gauge;  // in which gauge they are expressed, for reports
  // The shift of the column-scaled information used when the unshifted one
  // does not factor in double precision (0: none), and what it means.
  double shift = 0.0;
  std::string note;
  double seconds = 0.0;
};

// In which gauge the covariances of `problem` are expressed, for reports.
std::string CovarianceGauge(SmootherProblem* problem);

// Cross-covariances beyond the marginal blocks, for relative quantities (the
// landmark seen from the vehicle, the baseline between two landmarks): each
// requested landmark costs 3 solves with the factor.
struct CrossCovarianceOptions {
  std::vector<int> cross_landmarks;  // landmark slots
  // With `noise`: the landmark slots the camera's variance factor leaves out.
  std::set<int> noise_excluded;
};

// noise: when given, also the variance factors of the sensors' noise
// (noise_consistency.h) from the same factorization (its seconds: the fit's
// own time).
StatusOr<MarginalCovariances> ComputeMarginalCovariances(SmootherProblem* problem, int num_threads = 2,
                                                         const CrossCovarianceOptions& options = {},
                                                         NoiseConsistency* noise = nullptr);

}  // namespace obslam

#endif  // OBSLAM_SOLVER_MARGINAL_COVARIANCE_H_
