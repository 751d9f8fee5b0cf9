#ifndef OBSLAM_TESTS_SOLVER_EKF_GAUGE_PASSAGE_H_
#define OBSLAM_TESTS_SOLVER_EKF_GAUGE_PASSAGE_H_

// The EKF's gauge, by directions: two filters side by side over a dataset,
// from P0 and from P0 + N0 L N0^T (extra variance along the 4 gauge
// directions at the initial estimate). A filter with no information along
// N keeps their covariances' difference at N(x) L N(x)^T and their
// estimates equal (P H^T is the same since H N = 0).

#include <algorithm>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "obslam/core/dataset.h"
#include "obslam/solver/error_state_ekf.h"

namespace obslam::testing {

// The gauge directions at the filter's estimate, as columns over (dp, dv,
// psi, [db,] clones, dm_1, ...): translation t (dp = dp_c = dm_l = t) and
// yaw about up u (C = Exp(-psi) C_hat, psi = psi_c = -u; p, v, p_c and m_l
// move by u x a); no bias entries.
inline Eigen::MatrixXd GaugeDirections(const ErrorStateEkf& ekf) {
  const Eigen::Index n = ekf.covariance().rows();
  const Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n, 4);
  N.block<3, 3>(0, 0).setIdentity();
  N.block<3, 1>(0, 3) = u.cross(ekf.state().p_n);
  N.block<3, 1>(3, 3) = u.cross(ekf.state().v_n);
  N.block<3, 1>(6, 3) = -u;
  for (int k = 0; k < ekf.num_clones(); ++k) {
    N.block<3, 3>(ekf.CloneOffset(k), 0).setIdentity();
    N.block<3, 1>(ekf.CloneOffset(k), 3) = u.cross(ekf.clone(k).p_n);
    N.block<3, 1>(ekf.CloneOffset(k) + 3, 3) = -u;
  }
  for (int l = 0; l < ekf.num_landmarks(); ++l) {
    N.block<3, 3>(ekf.LandmarkOffset(l), 0).setIdentity();
    N.block<3, 1>(ekf.LandmarkOffset(l), 3) = u.cross(ekf.landmark(l));
  }
  return N;
}

// Over the epochs: the largest difference between the two covariances'
// difference and N L N^T, relative to |N L N^T|, the largest difference
// between their positions [m], the epochs and those that added landmarks.
struct GaugePassage {
  double covariance = 0.0, position_m = 0.0;
  int epochs = 0, landmarks_added = 0;
};

// `rows`: the dataset's observations or pixel observations in time order;
// update(filter, epoch) processes one epoch's. The passage ends where the
// filters' states stop matching (different landmarks or clones): a failure
// but for the standard EKF, which learns along N and parts ways.
template <class Row, class Update>
GaugePassage PassGaugeVarianceThrough(const Dataset& d, const EkfOptions& options, const std::vector<Row>& rows,
                                      Update update) {
  const Eigen::Matrix4d L = Eigen::Vector4d(0.5, 0.5, 0.5, 0.01).asDiagonal();  // m^2, rad^2
  Eigen::Matrix<double, 9, 9> P0 = Eigen::Matrix<double, 9, 9>::Zero();
  P0.diagonal() << Eigen::Vector3d::Constant(d.config.prior->position_var),
      Eigen::Vector3d::Constant(d.config.prior->velocity_var), Eigen::Vector3d::Constant(d.config.prior->attitude_var);
  ErrorStateEkf a(d.config, options, d.imu.front().t_ns, d.config.initial, P0);
  // The vehicle rows of N0 (P0 is the vehicle's (dp, dv, psi)).
  const Eigen::Matrix<double, 9, 4> N0 = GaugeDirections(a).topRows<9>();
  ErrorStateEkf b(d.config, options, d.imu.front().t_ns, d.config.initial, P0 + N0 * L * N0.transpose());
  GaugePassage g;
  std::size_t j = 0;
  std::vector<Row> epoch;
  for (std::size_t k = 0; k + 1 < d.imu.size(); ++k) {
    const TimeNs t_end = d.imu[k + 1].t_ns;
    while (j < rows.size() && rows[j].t_ns < t_end) {
      const TimeNs te = rows[j].t_ns;
      for (ErrorStateEkf* f : {&a, &b}) f->Propagate(d.imu[k], ToSeconds(te - f->t()));
      epoch.clear();
      for (; j < rows.size() && rows[j].t_ns == te; ++j) epoch.push_back(rows[j]);
      g.landmarks_added += update(a, epoch).initialized > 0 ? 1 : 0;
      update(b, epoch);
      if (a.num_landmarks() != b.num_landmarks() || a.num_clones() != b.num_clones()) {
        if (options.variant != EkfVariant::kStandard) {
          ADD_FAILURE() << "the filters' states part at epoch " << g.epochs;
        }
        return g;
      }
      const Eigen::MatrixXd N = GaugeDirections(a);
      const Eigen::MatrixXd expected = N * L * N.transpose();
      g.covariance = std::max(g.covariance, (b.covariance() - a.covariance() - expected).cwiseAbs().maxCoeff() /
                                                expected.cwiseAbs().maxCoeff());
      g.position_m = std::max(g.position_m, (b.state().p_n - a.state().p_n).norm());
      ++g.epochs;
    }
    for (ErrorStateEkf* f : {&a, &b}) f->Propagate(d.imu[k], ToSeconds(t_end - f->t()));
  }
  return g;
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_SOLVER_EKF_GAUGE_PASSAGE_H_
