#include "obslam/diagnostics/pwcs_observability.h"

#include <algorithm>

#include <glog/logging.h>

namespace obslam {

Eigen::MatrixXd PwcsLocalObservabilityMatrix(const PwcsModel& model, int segment,
                                             const PwcsOptions& options) {
  const PwcsSegment& seg = model.segments.at(static_cast<std::size_t>(segment));
  const int n_seen = static_cast<int>(seg.seen.size());
  const int n = kVehicleErrorDim + 3 * n_seen;
  // Augmented F (eq. 9) and H (eq. 10) over the states seen in the segment.
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, n);
  F.topLeftCorner<9, 9>() = ErrorDynamics(seg.f_n);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3 * n_seen, n);
  for (int c = 0; c < n_seen; ++c) {
    const Eigen::Vector3d r = model.landmarks_n[static_cast<std::size_t>(seg.seen[c])] - seg.p_start_n;
    H.block(3 * c, 0, 3, 9) = RelativePositionJacobianVehicle(r, options.sign);
    H.block(3 * c, LandmarkErrorOffset(c), 3, 3).setIdentity();
  }
  Eigen::MatrixXd Q(3 * n_seen * (options.max_power + 1), n);
  Eigen::MatrixXd HFk = H;
  for (int k = 0; k <= options.max_power; ++k) {
    Q.middleRows(3 * n_seen * k, 3 * n_seen) = HFk;
    HFk = HFk * F;
  }
  return Q;
}

namespace {

// Segment seg's rows at the transition Phi = Phi_{0->j}: H_cj F_j^k Phi for
// every landmark c it sees (the i-th of seg.seen), the k = 0 block with
// landmark index landmark(c, i).
template <typename LandmarkIndex>
void AppendSegmentRows(const PwcsModel& model, const PwcsSegment& seg, const Matrix9d& Phi,
                       const PwcsOptions& options, const LandmarkIndex& landmark, TomRows* sink) {
  CHECK_GE(options.max_power, 0);
  const Matrix9d F = ErrorDynamics(seg.f_n);
  for (std::size_t i = 0; i < seg.seen.size(); ++i) {
    const int c = seg.seen[i];
    const Eigen::Vector3d r = model.landmarks_n[static_cast<std::size_t>(c)] - seg.p_start_n;
    Matrix39d HFk = RelativePositionJacobianVehicle(r, options.sign);
    sink->AddLandmarkRows(landmark(c, static_cast<int>(i)), HFk * Phi);
    // The landmark block of H F^k is zero for k >= 1: vehicle rows only.
    for (int k = 1; k <= options.max_power; ++k) {
      HFk = HFk * F;
      sink->AddVehicleRows(HFk * Phi);
    }
  }
}

}  // namespace

void AppendPwcsLomRows(const PwcsModel& model, int segment, const PwcsOptions& options, TomRows* sink) {
  AppendSegmentRows(model, model.segments.at(static_cast<std::size_t>(segment)), Matrix9d::Identity(), options,
                    [](int /*c*/, int i) { return i; }, sink);
}

void AppendPwcsTomRows(const PwcsModel& model, const PwcsOptions& options, TomRows* sink) {
  Matrix9d Phi = Matrix9d::Identity();  // Phi_{0->j}
  for (const PwcsSegment& seg : model.segments) {
    AppendSegmentRows(model, seg, Phi, options, [](int c, int /*i*/) { return c; }, sink);
    Phi = ErrorTransition(seg.f_n, seg.duration_s, options.transition) * Phi;
  }
}

}  // namespace obslam
