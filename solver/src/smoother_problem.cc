#include "obslam/solver/smoother_problem.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <ceres/loss_function.h>
#include <glog/logging.h>

#include "obslam/core/camera_model.h"
#include "obslam/core/strapdown_ins.h"
#include "obslam/core/text_table.h"
#include "obslam/core/triangulation.h"
#include "obslam/solver/imu_factor.h"
#include "obslam/solver/landmark_factor.h"
#include "obslam/solver/nav_state_manifold.h"
#include "obslam/solver/prior_factors.h"
#include "obslam/solver/propagated_landmark_factor.h"
#include "obslam/solver/propagated_reprojection_factor.h"
#include "obslam/solver/reprojection_factor.h"

namespace obslam {

namespace {

ceres::LossFunction* MakeLoss(const SmootherOptions& options) {
  switch (options.robust_loss) {
    case RobustLoss::kHuber:
      return new ceres::HuberLoss(options.robust_scale);
    case RobustLoss::kCauchy:
      return new ceres::CauchyLoss(options.robust_scale);
    case RobustLoss::kNone:
      break;
  }
  return nullptr;
}

// y_b = h^{-1}(z) and its covariance J_h^{-1} diag(sigma^2) J_h^{-T}.
SmootherProblem::BodyObservation BodyObservationOf(const CameraSpec& camera, int keyframe, int landmark,
                                                   const Eigen::Vector3d& z, int frame) {
  const Eigen::Vector3d y_b = BodyVectorFromMeasurement(camera.model, z);
  return {keyframe, landmark, y_b, BodyVectorCovariance(camera, y_b), frame};
}

Status CheckInputs(const Dataset& d, const SmootherOptions& options) {
  if (d.imu.size() < 2) return Status::Error("dataset: imu.csv needs at least 2 samples");
  const bool pinhole = d.config.camera.model == CameraModel::kPinhole;
  if (pinhole ? d.pixel_observations.empty() : d.observations.empty()) {
    return Status::Error(pinhole ? "dataset: tracks.csv has no pixel observations"
                                 : "dataset: observations.csv has no observations");
  }
  const DatasetConfig& c = d.config;
  if (!(c.imu.accel_noise > 0.0) || !(c.imu.gyro_noise > 0.0)) {
    return Status::Error("dataset.yaml: imu.accel_noise and imu.gyro_noise_deg_s must be positive for the "
                         "smoother (they weigh the IMU factors)");
  }
  const Eigen::Vector3d sigma = pinhole ? Eigen::Vector3d::Constant(c.camera.pixel_noise) : MeasurementSigma(c.camera);
  if (!(sigma.minCoeff() > 0.0)) {
    return Status::Error("dataset.yaml: the camera noise must be positive for the smoother");
  }
  if (options.gauge == GaugeMode::kPrior && !c.prior) {
    return Status::Error("dataset.yaml has no prior: use the fixed or free gauge, or add a prior");
  }
  if (!(options.keyframe_interval_s >= 0.0 && options.keyframe_interval_s <= kMaxKeyframeIntervalS)) {
    return Status::Error("smoother: the keyframe interval must be a number of seconds in [0, 1e6], got " +
                         std::to_string(options.keyframe_interval_s));
  }
  if (options.landmark_prior && !c.landmark_prior_var) {
    return Status::Error("dataset.yaml has no landmark_prior_var for the landmark prior");
  }
  return Status::Ok();
}

}  // namespace

bool SmootherProblem::has_absolute_factors() const {
  for (FactorKind kind : kAllFactorKinds) {
    if (IsAbsolute(kind) && !factors(kind).empty()) return true;
  }
  return false;
}

ceres::ResidualBlockId SmootherProblem::AddFactor(FactorKind kind, ceres::CostFunction* cost,
                                                  ceres::LossFunction* loss, const std::vector<double*>& blocks) {
  CHECK_EQ(blocks.size(), BlockRoles(kind).size()) << ToString(kind);
  const ceres::ResidualBlockId id = problem_->AddResidualBlock(cost, loss, blocks);
  factors_[static_cast<std::size_t>(kind)].push_back(id);
  return id;
}

void SmootherProblem::Drop(TimeNs t) {
  if (dropped_observations_ == 0 || t < dropped_from_) dropped_from_ = t;
  if (dropped_observations_ == 0 || t > dropped_to_) dropped_to_ = t;
  ++dropped_observations_;
}

ImuBiases SmootherProblem::Biases(int k) const { return BiasesFromBlock(biases_[BiasIndex(k)].data()); }

void SmootherProblem::ReinitializeLandmark(int l) {
  const std::size_t i = static_cast<std::size_t>(l);
  if (known_[i]) return;
  if (camera_model_ == CameraModel::kPinhole) {
    if (const std::optional<Eigen::Vector3d> m = Triangulate(pixel_rays_[i])) landmarks_[i] = *m;
    return;
  }
  const NavState x = EpochState(first_keyframe_[i], first_frame_[i]);
  landmarks_[i] = x.p_n + x.C_nb * BodyVectorFromMeasurement(camera_model_, first_z_[i]);
}

const ImuPreintegration& SmootherProblem::Preintegration(int k) const {
  const auto* imu = dynamic_cast<const ImuFactor*>(
      problem_->GetCostFunctionForResidualBlock(factors(FactorKind::kImu)[static_cast<std::size_t>(k)]));
  return imu->preintegration();
}

void SmootherProblem::PredictFrom(int from) {
  const Eigen::Vector3d g_n = GravityNav(gravity_);
  for (int k = from; k + 1 < num_keyframes(); ++k) {
    if (bias_mode_ == BiasMode::kRandomWalk) std::copy(bias_block(k), bias_block(k) + 6, bias_block(k + 1));
    const NavStateBlock next = ToBlock(Preintegration(k).Predict(State(k), Biases(k), g_n));
    std::copy(next.begin(), next.end(), state_block(k + 1));
  }
  // A pixel track reaching past `from` is triangulated again from all its
  // rays, so that it lies in front of the predicted cameras too.
  for (int l = 0; l < num_landmarks(); ++l) {
    const int last = camera_model_ == CameraModel::kPinhole ? pixel_rays_[static_cast<std::size_t>(l)].back().keyframe
                                                            : first_keyframe(l);
    if (last >= from) ReinitializeLandmark(l);
  }
}

int SmootherProblem::KeyframeOf(const double* block) const {
  if (states_.empty() || block < states_.front().data() || block > states_.back().data()) return -1;
  const std::ptrdiff_t offset = block - states_.front().data();
  return offset % kNavStateAmbientSize == 0 ? static_cast<int>(offset / kNavStateAmbientSize) : -1;
}

int SmootherProblem::BiasOf(const double* block) const {
  if (biases_.empty() || block < biases_.front().data() || block > biases_.back().data()) return -1;
  const std::ptrdiff_t offset = block - biases_.front().data();
  return offset % 6 == 0 ? static_cast<int>(offset / 6) : -1;
}

int SmootherProblem::LandmarkOf(const double* block) const {
  if (landmarks_.empty() || block < landmarks_.front().data() || block > landmarks_.back().data()) return -1;
  const std::ptrdiff_t offset = block - landmarks_.front().data();
  return offset % 3 == 0 ? static_cast<int>(offset / 3) : -1;
}

namespace {

// The median interval between IMU samples [ns] (at least 2 samples).
TimeNs MedianImuInterval(const std::vector<ImuSample>& imu) {
  std::vector<TimeNs> dt;
  dt.reserve(imu.size() - 1);
  for (std::size_t i = 1; i < imu.size(); ++i) dt.push_back(imu[i].t_ns - imu[i - 1].t_ns);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

// Sorted times with those within `merge` of the first of a run removed.
std::vector<TimeNs> Epochs(std::vector<TimeNs> times, TimeNs merge) {
  std::sort(times.begin(), times.end());
  std::vector<TimeNs> out;
  for (TimeNs t : times) {
    if (out.empty() || t - out.back() >= merge) out.push_back(t);
  }
  return out;
}

// The index of the epoch holding t: the last epoch at or before t.
std::size_t EpochOf(const std::vector<TimeNs>& epochs, TimeNs t) {
  const auto it = std::upper_bound(epochs.begin(), epochs.end(), t);
  return it == epochs.begin() ? 0 : static_cast<std::size_t>(it - epochs.begin() - 1);
}

// The epoch nearest to t.
std::size_t NearestEpoch(const std::vector<TimeNs>& epochs, TimeNs t) {
  const std::size_t k = EpochOf(epochs, t);
  if (k + 1 < epochs.size() && epochs[k + 1] - t < t - epochs[k]) return k + 1;
  return k;
}

// The camera epochs that are keyframes (SmootherOptions::keyframe_interval_s):
// the first, each at least `interval` after the last one kept, and those in
// `always`; the others go to *frames.
std::vector<TimeNs> SelectKeyframes(const std::vector<TimeNs>& epochs, TimeNs interval,
                                    const std::set<TimeNs>& always, std::vector<TimeNs>* frames) {
  std::vector<TimeNs> keyframes;
  for (TimeNs t : epochs) {
    if (keyframes.empty() || t - keyframes.back() >= interval - SmootherProblem::kSimultaneousNs || always.count(t) > 0) {
      keyframes.push_back(t);
    } else {
      frames->push_back(t);
    }
  }
  return keyframes;
}

// The camera epochs (of `epochs`) at which a surveyed landmark is observed:
// they stay keyframes (the surveyed-landmark factor sees a keyframe's state).
std::set<TimeNs> SurveyedEpochs(const Dataset& d, const std::map<int, Eigen::Vector3d>& surveyed,
                                const std::vector<TimeNs>& epochs) {
  std::set<TimeNs> at;
  for (const PixelObservation& o : d.pixel_observations) {
    if (surveyed.count(o.track_id) > 0) at.insert(epochs[EpochOf(epochs, o.t_ns)]);
  }
  for (const Observation& o : d.observations) {
    if (surveyed.count(o.landmark_id) > 0) at.insert(epochs[EpochOf(epochs, o.t_ns)]);
  }
  return at;
}

// The IMU sample holding at time t.
const ImuSample& HeldSample(const std::vector<ImuSample>& imu, TimeNs t) {
  const auto it = std::upper_bound(imu.begin(), imu.end(), t, [](TimeNs x, const ImuSample& s) { return x < s.t_ns; });
  return it == imu.begin() ? imu.front() : *std::prev(it);
}

}  // namespace

StatusOr<std::unique_ptr<SmootherProblem>> SmootherProblem::Build(const Dataset& d, const SmootherOptions& options,
                                                                  const SmootherProblem* warm_start,
                                                                  bool warm_landmarks) {
  if (Status s = CheckInputs(d, options); !s.ok()) return s;
  const DatasetConfig& c = d.config;
  std::unique_ptr<SmootherProblem> p(new SmootherProblem());
  p->dataset_ = d;
  p->options_ = options;
  p->gauge_ = options.gauge;
  p->camera_model_ = c.camera.model;
  p->gravity_ = c.gravity;
  StatusOr<BiasMode> biases = ResolveBiasMode(options.biases, c.imu);
  if (!biases.ok()) return biases.status();
  p->bias_mode_ = biases.value();

  // Keyframes: the first IMU sample and the camera epochs inside the log,
  // then the position fixes farther than an IMU period from all of them.
  const TimeNs t_first = d.imu.front().t_ns;
  const TimeNs t_last = d.imu.back().t_ns;
  const TimeNs imu_period = MedianImuInterval(d.imu);
  const auto inside = [&](TimeNs t) { return t >= t_first && t <= t_last; };
  std::vector<TimeNs> times = {t_first};
  const auto add_time = [&](TimeNs t) {
    if (inside(t)) {
      times.push_back(t);
    } else {
      p->Drop(t);
    }
  };
  for (const Observation& o : d.observations) add_time(o.t_ns);
  for (const PixelObservation& o : d.pixel_observations) add_time(o.t_ns);
  std::vector<TimeNs> camera_epochs = Epochs(times, kSimultaneousNs);
  // Landmarks surveyed in landmarks.csv are held at their position.
  std::map<int, Eigen::Vector3d> surveyed;
  if (d.landmarks) {
    for (const LandmarkSpec& lm : *d.landmarks) {
      if (lm.known) surveyed[lm.id] = lm.m_n;
    }
  }
  std::vector<TimeNs> frame_times;
  if (options.keyframe_interval_s > 0.0) {
    // The epochs a position fix attaches to stay keyframes too (the fix's
    // factor holds the keyframe's state).
    std::set<TimeNs> always = SurveyedEpochs(d, surveyed, camera_epochs);
    for (const PositionFix& f : d.position_fixes) {
      if (!inside(f.t_ns)) continue;
      const TimeNs nearest = camera_epochs[NearestEpoch(camera_epochs, f.t_ns)];
      if (std::abs(f.t_ns - nearest) < imu_period) always.insert(nearest);
    }
    camera_epochs = SelectKeyframes(camera_epochs, FromSeconds(options.keyframe_interval_s), always, &frame_times);
  }
  times = camera_epochs;
  for (const PositionFix& f : d.position_fixes) {
    if (!inside(f.t_ns)) {
      p->Drop(f.t_ns);
      continue;
    }
    const TimeNs nearest = camera_epochs[NearestEpoch(camera_epochs, f.t_ns)];
    if (std::abs(f.t_ns - nearest) >= imu_period) times.push_back(f.t_ns);
  }
  p->times_ = Epochs(std::move(times), kSimultaneousNs);
  if (p->times_.size() < 2 && !frame_times.empty()) {
    return Status::Error("smoother: the keyframe interval (" + FormatG(options.keyframe_interval_s, 6) +
                         " s) leaves no keyframe after the first: choose one shorter than the flight");
  }
  if (p->times_.size() < 2) return Status::Error("dataset: no observation or position fix inside the IMU log");
  const int K = p->num_keyframes();

  // Initial values: the strapdown INS from the dataset's estimate.
  const ImuBiases b0 = c.biases.value_or(ImuBiases{});
  const Eigen::Vector3d g_n = c.gravity_n();
  const InsTrajectory ins = Mechanize(c.initial, d.imu, g_n, b0);
  p->states_ = BlockArray<NavStateBlock>(static_cast<std::size_t>(K), NavStateBlock{});
  for (std::size_t k = 0; k < p->states_.size(); ++k) p->states_[k] = ToBlock(StateAt(ins, d.imu, p->times_[k], g_n, b0));
  p->states_.front() = ToBlock(c.initial);
  for (std::size_t k = 0; k < p->states_.size(); ++k) {
    if (!std::all_of(p->states_[k].begin(), p->states_[k].end(), [](double x) { return std::isfinite(x); })) {
      return Status::Error("imu.csv: the strapdown INS from dataset.yaml's initial state reaches a non-finite state "
                           "by t = " + std::to_string(p->times_[k]) + " ns: check the readings before it");
    }
  }
  const std::size_t bias_blocks = p->bias_mode_ == BiasMode::kRandomWalk ? static_cast<std::size_t>(K) : 1;
  SmootherProblem::BiasBlock b0_block;
  Eigen::Map<Eigen::Matrix<double, 6, 1>>(b0_block.data()) << b0.accel, b0.gyro;
  p->biases_ = BlockArray<SmootherProblem::BiasBlock>(bias_blocks, b0_block);
  if (warm_start != nullptr) {
    if (warm_start->times_ != p->times_ || warm_start->biases_.size() != p->biases_.size()) {
      return Status::Error("smoother: the warm start has other keyframes or bias blocks than the problem");
    }
    std::copy(warm_start->states_.begin(), warm_start->states_.end(), p->states_.begin());
    std::copy(warm_start->biases_.begin(), warm_start->biases_.end(), p->biases_.begin());
    p->ins_estimate_ = false;
  }

  ceres::Problem::Options problem_options;
  p->problem_ = std::make_unique<ceres::Problem>(problem_options);
  ceres::Problem& problem = *p->problem_;
  for (int k = 0; k < K; ++k) {
    const bool held = k == 0 && p->gauge_ == GaugeMode::kFixed;
    problem.AddParameterBlock(p->state_block(k), kNavStateAmbientSize,
                              new NavStateManifold(held ? kGaugeHeldDirections : std::array<bool, 9>{}));
  }
  for (SmootherProblem::BiasBlock& b : p->biases_) problem.AddParameterBlock(b.data(), 6);
  if (p->bias_mode_ == BiasMode::kNone) problem.SetParameterBlockConstant(p->biases_[0].data());

  // IMU factors, bias random walk and bias prior.
  const ImuNoise noise{c.imu.accel_noise, c.imu.gyro_noise};
  std::size_t hint = 0;
  for (int k = 0; k + 1 < K; ++k) {
    const TimeNs ti = p->times_[static_cast<std::size_t>(k)];
    const TimeNs tj = p->times_[static_cast<std::size_t>(k + 1)];
    while (hint + 1 < d.imu.size() && d.imu[hint + 1].t_ns <= ti) ++hint;
    auto factor = std::make_unique<ImuFactor>(ImuPreintegration::Between(d.imu, ti, tj, b0, noise, hint), g_n);
    if (!factor->ok()) {
      return Status::Error("imu.csv: the IMU factor between the keyframes at t = " + std::to_string(ti) + " and " +
                           std::to_string(tj) + " ns has no usable covariance (check the IMU noise, and the timestamps and readings there)");
    }
    p->AddFactor(FactorKind::kImu, factor.release(), nullptr,
                 {p->state_block(k), p->state_block(k + 1), p->bias_block(k)});
    if (p->bias_mode_ == BiasMode::kRandomWalk) {
      p->AddFactor(FactorKind::kBiasRandomWalk,
                   new BiasRandomWalkFactor(c.imu.accel_bias_random_walk, c.imu.gyro_bias_random_walk,
                                            ToSeconds(tj - ti)),
                   nullptr, {p->bias_block(k), p->bias_block(k + 1)});
    }
  }
  if (p->bias_mode_ != BiasMode::kNone) {
    p->AddFactor(FactorKind::kBiasPrior,
                 new BiasPriorFactor(b0, std::sqrt(c.bias_prior_or_default().accel_var),
                                     std::sqrt(c.bias_prior_or_default().gyro_var)),
                 nullptr,
                 {p->bias_block(0)});
  }
  if (p->gauge_ == GaugeMode::kPrior) {
    p->AddFactor(FactorKind::kStatePrior, new NavStatePriorFactor(c.initial, *c.prior), nullptr, {p->state_block(0)});
  }

  // Position fixes: at their keyframe, or propagated from the nearest one.
  for (const PositionFix& f : d.position_fixes) {
    if (!inside(f.t_ns)) continue;
    const std::size_t k = NearestEpoch(p->times_, f.t_ns);
    const TimeNs offset = f.t_ns - p->times_[k];
    const Eigen::Vector3d f_b = HeldSample(d.imu, f.t_ns).f_b - b0.accel;
    p->AddFactor(FactorKind::kPositionFix, new PositionFactor(f.p_n, f.sigma, ToSeconds(offset), f_b, g_n), nullptr,
                 {p->state_block(static_cast<int>(k))});
  }

  // Landmarks: surveyed ones from landmarks.csv, the others at their first observation.
  p->AddFrames(frame_times);
  if (c.camera.model == CameraModel::kPinhole) {
    p->AddPixelTracks(options, surveyed);
    if (warm_start != nullptr && warm_landmarks) p->CopyLandmarks(*warm_start);
    if (Status s = p->CheckFinite(); !s.ok()) return s;
    return p;
  }
  std::map<int, int> index_of;
  std::set<int> observed;  // inside the IMU log
  for (const Observation& o : d.observations) {
    if (inside(o.t_ns)) observed.insert(o.landmark_id);
  }
  p->landmarks_ = BlockArray<Eigen::Vector3d>(observed.size(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d sigma = MeasurementSigma(c.camera);
  for (const Observation& o : d.observations) {
    if (!inside(o.t_ns)) continue;
    const int k = static_cast<int>(EpochOf(p->times_, o.t_ns));
    const int frame = p->FrameOf(o.t_ns, k);
    auto it = index_of.find(o.landmark_id);
    if (it == index_of.end()) {
      const NavState x = p->EpochState(k, frame);
      const auto s = surveyed.find(o.landmark_id);
      const bool known = s != surveyed.end();
      const int l = static_cast<int>(index_of.size());
      p->landmarks_[static_cast<std::size_t>(l)] =
          known ? s->second : Eigen::Vector3d(x.p_n + x.C_nb * BodyVectorFromMeasurement(c.camera.model, o.z));
      p->landmark_ids_.push_back(o.landmark_id);
      p->known_.push_back(known);
      p->first_keyframe_.push_back(k);
      p->first_frame_.push_back(frame);
      p->first_z_.push_back(o.z);
      it = index_of.emplace(o.landmark_id, l).first;
      double* m = p->landmark_block(it->second);
      problem.AddParameterBlock(m, 3);
      if (known) {
        problem.SetParameterBlockConstant(m);
      } else if (options.landmark_prior) {
        p->AddFactor(FactorKind::kLandmarkPrior, new LandmarkPriorFactor(p->Landmark(it->second), *c.landmark_prior_var),
                     nullptr, {m});
      }
    }
    p->body_observations_.push_back(BodyObservationOf(c.camera, k, it->second, o.z, frame));
    if (frame >= 0) {  // never a surveyed landmark's (SurveyedEpochs)
      p->AddFactor(FactorKind::kPropagatedObservation,
                   new PropagatedLandmarkFactor(c.camera.model, o.z, sigma,
                                                p->frames_[static_cast<std::size_t>(frame)].delta, g_n),
                   MakeLoss(options), {p->state_block(k), p->bias_block(k), p->landmark_block(it->second)});
    } else {
      p->AddFactor(p->landmark_known(it->second) ? FactorKind::kKnownLandmark : FactorKind::kLandmark,
                   new LandmarkFactor(c.camera.model, o.z, sigma), MakeLoss(options),
                   {p->state_block(k), p->landmark_block(it->second)});
    }
  }
  if (warm_start != nullptr && warm_landmarks) p->CopyLandmarks(*warm_start);
  if (Status s = p->CheckFinite(); !s.ok()) return s;
  return p;
}

void SmootherProblem::CopyLandmarks(const SmootherProblem& from) {
  std::map<int, int> slot_of;
  for (int l = 0; l < from.num_landmarks(); ++l) {
    if (!from.landmark_known(l)) slot_of[from.landmark_id(l)] = l;
  }
  for (int l = 0; l < num_landmarks(); ++l) {
    const auto it = slot_of.find(landmark_id(l));
    if (it == slot_of.end() || landmark_known(l)) continue;
    landmarks_[static_cast<std::size_t>(l)] = from.Landmark(it->second);
  }
}

Status SmootherProblem::Retriangulate() {
  StatusOr<std::unique_ptr<SmootherProblem>> fresh = Build(dataset_, options_, this);
  if (!fresh.ok()) return fresh.status();
  *this = std::move(*fresh.value());
  return Status::Ok();
}

std::optional<Eigen::Vector3d> SmootherProblem::Triangulate(const std::vector<PixelRay>& rays) const {
  const std::vector<PinholeCamera>& cameras = dataset_.config.camera.pinhole_cameras;
  std::vector<TriangulationRay> nav_rays;
  nav_rays.reserve(rays.size());
  for (const PixelRay& r : rays) {
    const NavState x = RayState(r);
    const PinholeCamera& camera = cameras[static_cast<std::size_t>(r.camera)];
    nav_rays.push_back({x.p_n + x.C_nb * camera.r_b(), x.C_nb * camera.C_bc() * r.ray_c});
  }
  const StatusOr<TriangulatedPoint> point = TriangulatePoint(nav_rays);
  if (!point.ok()) return std::nullopt;
  // Every pixel's factor must be defined there (in front of its camera, in
  // its lens model's domain).
  for (const PixelRay& r : rays) {
    const NavState x = RayState(r);
    const PinholeCamera& camera = cameras[static_cast<std::size_t>(r.camera)];
    Eigen::Vector2d uv;
    if (!camera.Project(camera.CameraFromBody(x.C_nb.transpose() * (point.value().m_n - x.p_n)), &uv)) {
      return std::nullopt;
    }
  }
  return point.value().m_n;
}

void SmootherProblem::AddFrames(const std::vector<TimeNs>& frame_times) {
  const Dataset& d = dataset_;
  // The IMU preintegrated from the keyframe before each frame at the IMU
  // factors' linearisation bias; a frame after another of the same keyframe
  // continues its preintegration.
  const ImuBiases b0 = d.config.biases.value_or(ImuBiases{});
  const ImuNoise noise{d.config.imu.accel_noise, d.config.imu.gyro_noise};
  frames_.clear();
  std::size_t hint = 0;
  for (TimeNs t : frame_times) {
    const int k = static_cast<int>(EpochOf(times_, t));
    const TimeNs t_k = times_[static_cast<std::size_t>(k)];
    std::shared_ptr<ImuPreintegration> delta;
    if (!frames_.empty() && frames_.back().keyframe == k) {
      delta = std::make_shared<ImuPreintegration>(*frames_.back().delta);
      delta->Extend(d.imu, frames_.back().t_ns, t, &hint);
    } else if (t > t_k) {
      while (hint + 1 < d.imu.size() && d.imu[hint + 1].t_ns <= t_k) ++hint;
      delta = std::make_shared<ImuPreintegration>(ImuPreintegration::Between(d.imu, t_k, t, b0, noise, hint));
    } else {
      delta = std::make_shared<ImuPreintegration>(b0, noise);  // no time to carry over (its observations are the keyframe's)
    }
    frames_.push_back({k, t, std::move(delta)});
  }
}

int SmootherProblem::FrameOf(TimeNs t, int k) const {
  if (frames_.empty() || t - times_[static_cast<std::size_t>(k)] < kSimultaneousNs) return -1;
  const auto after = std::upper_bound(frames_.begin(), frames_.end(), t,
                                      [](TimeNs x, const PropagatedFrame& f) { return x < f.t_ns; });
  if (after == frames_.begin()) return -1;
  const auto f = std::prev(after);
  return f->t_ns > times_[static_cast<std::size_t>(k)] ? static_cast<int>(f - frames_.begin()) : -1;
}

NavState SmootherProblem::EpochState(int keyframe, int frame) const {
  if (frame < 0) return State(keyframe);
  return frames_[static_cast<std::size_t>(frame)].delta->Predict(State(keyframe), Biases(keyframe),
                                                                  GravityNav(gravity_));
}

void SmootherProblem::AddPixelTracks(const SmootherOptions& options, const std::map<int, Eigen::Vector3d>& surveyed) {
  const Dataset& d = dataset_;
  const CameraSpec& camera = d.config.camera;
  const TimeNs t_first = d.imu.front().t_ns;
  const TimeNs t_last = d.imu.back().t_ns;
  // Each track's pixels inside the IMU log, as rays.
  std::map<int, std::vector<PixelRay>> tracks;
  for (const PixelObservation& o : d.pixel_observations) {
    if (o.t_ns < t_first || o.t_ns > t_last) continue;
    Eigen::Vector3d ray_c;
    if (!camera.pinhole_cameras[static_cast<std::size_t>(o.camera)].Unproject(o.uv, &ray_c)) {
      ++untriangulated_pixels_;
      continue;
    }
    const int k = static_cast<int>(EpochOf(times_, o.t_ns));
    tracks[o.track_id].push_back({k, o.camera, ray_c, o.uv, FrameOf(o.t_ns, k)});
  }
  std::vector<std::pair<int, Eigen::Vector3d>> placed;  // track id, landmark
  std::vector<std::vector<PixelRay>> placed_rays;
  for (auto& [id, rays] : tracks) {
    const auto s = surveyed.find(id);
    std::optional<Eigen::Vector3d> m = s != surveyed.end() ? std::optional<Eigen::Vector3d>(s->second) : Triangulate(rays);
    if (!m) {
      ++untriangulated_tracks_;
      untriangulated_pixels_ += static_cast<int>(rays.size());
      continue;
    }
    placed.emplace_back(id, *m);
    placed_rays.push_back(std::move(rays));
  }
  landmarks_ = BlockArray<Eigen::Vector3d>(placed.size(), Eigen::Vector3d::Zero());
  ceres::Problem& problem = *problem_;
  for (std::size_t l = 0; l < placed.size(); ++l) {
    const auto& [id, m_n] = placed[l];
    const bool known = surveyed.count(id) > 0;
    landmarks_[l] = m_n;
    landmark_ids_.push_back(id);
    known_.push_back(known);
    // The first keyframe with two rays of the track up to it: windows
    // (solve_form.h) take a landmark from there on, so that it is determined.
    const std::vector<PixelRay>& rays = placed_rays[l];
    int determined = rays.back().keyframe;
    for (std::size_t j = 1; j < rays.size(); ++j) {
      if (rays[j].keyframe != rays[0].keyframe || rays[j].frame != rays[0].frame ||
          rays[j].camera != rays[0].camera) {
        determined = rays[j].keyframe;
        break;
      }
    }
    first_keyframe_.push_back(determined);
    first_frame_.push_back(-1);
    first_z_.push_back(Eigen::Vector3d::Zero());
    double* m = landmark_block(static_cast<int>(l));
    problem.AddParameterBlock(m, 3);
    if (known) {
      problem.SetParameterBlockConstant(m);
    } else if (options.landmark_prior) {
      AddFactor(FactorKind::kLandmarkPrior, new LandmarkPriorFactor(m_n, *d.config.landmark_prior_var), nullptr, {m});
    }
    for (const PixelRay& r : placed_rays[l]) {
      const PinholeCamera& pinhole = camera.pinhole_cameras[static_cast<std::size_t>(r.camera)];
      if (r.frame >= 0) {
        AddFactor(FactorKind::kPropagatedObservation,
                  new PropagatedReprojectionFactor(pinhole, r.uv, camera.pixel_noise,
                                                   frames_[static_cast<std::size_t>(r.frame)].delta,
                                                   GravityNav(gravity_)),
                  MakeLoss(options), {state_block(r.keyframe), bias_block(r.keyframe), m});
        continue;
      }
      AddFactor(known ? FactorKind::kKnownLandmark : FactorKind::kLandmark,
                new ReprojectionFactor(pinhole, r.uv, camera.pixel_noise), MakeLoss(options),
                {state_block(r.keyframe), m});
    }
  }
  pixel_rays_ = std::move(placed_rays);
}

Status SmootherProblem::CheckFinite() const {
  for (FactorKind kind : kAllFactorKinds) {
    for (ceres::ResidualBlockId id : factors(kind)) {
      const ceres::CostFunction* cost = problem_->GetCostFunctionForResidualBlock(id);
      std::vector<double> r(static_cast<std::size_t>(cost->num_residuals()));
      double value = 0.0;
      const bool evaluated = problem_->EvaluateResidualBlock(id, false, &value, r.data(), nullptr);
      bool finite = evaluated;
      for (double x : r) finite = finite && std::isfinite(x);
      if (finite) continue;
      // Name the factor by its keyframe time and landmark.
      std::vector<double*> blocks;
      problem_->GetParameterBlocksForResidualBlock(id, &blocks);
      std::string where;
      for (double* b : blocks) {
        if (const int k = KeyframeOf(b); k >= 0) {
          where += (where.empty() ? "" : ", ") + std::string("keyframe at t = ") + std::to_string(times_[static_cast<std::size_t>(k)]) + " ns";
        } else if (const int l = LandmarkOf(b); l >= 0) {
          where += (where.empty() ? "" : ", ") + std::string("landmark ") + std::to_string(landmark_id(l));
        }
      }
      return Status::Error("dataset: " + ToString(kind) + " (" + where + ") " +
                           (evaluated ? "evaluate to a non-finite residual" : "cannot be evaluated") +
                           " at the initial estimate: check the readings of imu.csv and observations.csv there "
                           "and dataset.yaml's initial state");
    }
  }
  return Status::Ok();
}

}  // namespace obslam
