#include "obslam/core/lens_distortion.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace obslam {

namespace {

constexpr double kHalfPi = 1.57079632679489661923;
constexpr int kMaxNewtonIterations = 60;
// Below this radius the equidistant ratio theta_d / r is evaluated by its
// series 1 + (k1 - 1/3) r^2 (error O(r^4) < 1e-28).
constexpr double kSmallRadius = 1e-7;

// theta_d(theta) and its derivative for the equidistant model.
double ThetaD(const std::array<double, 4>& k, double theta, double* derivative) {
  const double t2 = theta * theta;
  const double poly = 1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3])));
  if (derivative != nullptr) {
    *derivative = 1.0 + t2 * (3.0 * k[0] + t2 * (5.0 * k[1] + t2 * (7.0 * k[2] + t2 * 9.0 * k[3])));
  }
  return theta * poly;
}

// Smallest positive s = r^2 at which d/dr [r (1 + k1 r^2 + k2 r^4)] =
// 1 + 3 k1 s + 5 k2 s^2 vanishes; infinity if none.
double RadialTangentialMaxRadiusSquared(double k1, double k2) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double a = 5.0 * k2;
  const double b = 3.0 * k1;
  if (a == 0.0) return b < 0.0 ? -1.0 / b : kInf;
  const double discriminant = b * b - 4.0 * a;
  if (discriminant < 0.0) return kInf;
  const double root = std::sqrt(discriminant);
  double best = kInf;
  for (double s : {(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)}) {
    if (s > 0.0) best = std::min(best, s);
  }
  return best;
}

// First theta in (0, pi/2) at which d theta_d / d theta vanishes; pi/2 if none.
double EquidistantMaxTheta(const std::array<double, 4>& k) {
  constexpr int kSteps = 1 << 12;
  double previous = 0.0;
  for (int i = 1; i <= kSteps; ++i) {
    const double theta = kHalfPi * i / kSteps;
    double slope = 0.0;
    ThetaD(k, theta, &slope);
    if (slope <= 0.0) {
      double lo = previous;
      double hi = theta;
      for (int j = 0; j < 60; ++j) {
        const double mid = 0.5 * (lo + hi);
        ThetaD(k, mid, &slope);
        (slope > 0.0 ? lo : hi) = mid;
      }
      return lo;
    }
    previous = theta;
  }
  return kHalfPi;
}

double Tolerance(const Eigen::Vector2d& d) { return 1e-13 * std::max(1.0, d.norm()); }

}  // namespace

std::string ToString(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone:
      return "none";
    case DistortionModel::kRadialTangential:
      return "radial-tangential";
    case DistortionModel::kEquidistant:
      return "equidistant";
  }
  return "none";
}

bool FromString(std::string_view text, DistortionModel* model) {
  if (text == "none") {
    *model = DistortionModel::kNone;
  } else if (text == "radial-tangential" || text == "radtan" || text == "plumb_bob") {
    *model = DistortionModel::kRadialTangential;
  } else if (text == "equidistant" || text == "fisheye") {
    *model = DistortionModel::kEquidistant;
  } else {
    return false;
  }
  return true;
}

int CoefficientCount(DistortionModel model) { return model == DistortionModel::kNone ? 0 : 4; }

LensDistortion::LensDistortion(DistortionModel model, const std::array<double, 4>& k)
    : model_(model), k_(k) {
  if (model_ == DistortionModel::kRadialTangential) {
    max_radius_squared_ = RadialTangentialMaxRadiusSquared(k_[0], k_[1]);
  } else if (model_ == DistortionModel::kEquidistant) {
    max_theta_ = EquidistantMaxTheta(k_);
    max_radius_squared_ = max_theta_ < kHalfPi ? std::pow(std::tan(max_theta_), 2)
                                               : std::numeric_limits<double>::infinity();
  }
}

StatusOr<LensDistortion> LensDistortion::Create(DistortionModel model,
                                                const std::vector<double>& coefficients) {
  const int expected = CoefficientCount(model);
  if (static_cast<int>(coefficients.size()) != expected) {
    return Status::Error("the " + ToString(model) + " model takes " + std::to_string(expected) +
                         " coefficients, got " + std::to_string(coefficients.size()));
  }
  std::array<double, 4> k = {0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < expected; ++i) {
    if (!std::isfinite(coefficients[i])) {
      return Status::Error("coefficient " + std::to_string(i + 1) + " is not finite");
    }
    k[i] = coefficients[i];
  }
  return LensDistortion(model, k);
}

Eigen::Vector2d LensDistortion::Distort(const Eigen::Vector2d& m, Eigen::Matrix2d* J) const {
  const double x = m.x();
  const double y = m.y();
  switch (model_) {
    case DistortionModel::kNone:
      if (J != nullptr) J->setIdentity();
      return m;
    case DistortionModel::kRadialTangential: {
      const auto [k1, k2, p1, p2] = k_;
      const double r2 = x * x + y * y;
      const double radial = 1.0 + r2 * (k1 + r2 * k2);
      if (J != nullptr) {
        const double c = 2.0 * (k1 + 2.0 * k2 * r2);  // d radial / d r2, doubled
        (*J)(0, 0) = radial + c * x * x + 2.0 * p1 * y + 6.0 * p2 * x;
        (*J)(0, 1) = c * x * y + 2.0 * p1 * x + 2.0 * p2 * y;
        (*J)(1, 0) = c * x * y + 2.0 * p1 * x + 2.0 * p2 * y;
        (*J)(1, 1) = radial + c * y * y + 6.0 * p1 * y + 2.0 * p2 * x;
      }
      return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
              y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
    }
    case DistortionModel::kEquidistant: {
      const double r = m.norm();
      // d = s(r) m with s = theta_d / r; dD/dm = s I + (s'(r) / r) m m^T.
      double s = 0.0;
      double ds_over_r = 0.0;
      if (r < kSmallRadius) {
        s = 1.0 + (k_[0] - 1.0 / 3.0) * r * r;
        ds_over_r = 2.0 * (k_[0] - 1.0 / 3.0);
      } else {
        const double theta = std::atan(r);
        double dtheta_d = 0.0;
        const double theta_d = ThetaD(k_, theta, &dtheta_d);
        s = theta_d / r;
        const double ds = (dtheta_d / (1.0 + r * r) - s) / r;
        ds_over_r = ds / r;
      }
      if (J != nullptr) *J = s * Eigen::Matrix2d::Identity() + ds_over_r * m * m.transpose();
      return s * m;
    }
  }
  return m;
}

bool LensDistortion::InDomain(const Eigen::Vector2d& m) const {
  if (!m.allFinite() || !(m.squaredNorm() < max_radius_squared_)) return false;
  Eigen::Matrix2d J;
  Distort(m, &J);
  return J.determinant() > 0.0;
}

bool LensDistortion::Undistort(const Eigen::Vector2d& d, Eigen::Vector2d* m) const {
  if (!d.allFinite()) return false;
  switch (model_) {
    case DistortionModel::kNone:
      *m = d;
      return true;
    case DistortionModel::kRadialTangential:
      return UndistortRadialTangential(d, m);
    case DistortionModel::kEquidistant:
      return UndistortEquidistant(d, m);
  }
  return false;
}

bool LensDistortion::UndistortRadialTangential(const Eigen::Vector2d& d, Eigen::Vector2d* m) const {
  // Newton's method from m = d, each step halved until it stays in the
  // domain and reduces the error.
  Eigen::Vector2d x = d;
  if (!InDomain(x)) x.setZero();
  Eigen::Matrix2d J;
  Eigen::Vector2d error = Distort(x, &J) - d;
  for (int i = 0; i < kMaxNewtonIterations && error.norm() > Tolerance(d); ++i) {
    if (!(J.determinant() > 0.0)) return false;
    const Eigen::Vector2d step = J.lu().solve(error);
    double scale = 1.0;
    bool reduced = false;
    for (int halving = 0; halving < 40 && !reduced; ++halving, scale *= 0.5) {
      const Eigen::Vector2d trial = x - scale * step;
      if (!InDomain(trial)) continue;
      Eigen::Matrix2d J_trial;
      const Eigen::Vector2d trial_error = Distort(trial, &J_trial) - d;
      if (trial_error.norm() < error.norm()) {
        x = trial;
        error = trial_error;
        J = J_trial;
        reduced = true;
      }
    }
    if (!reduced) break;
  }
  if (!(error.norm() <= Tolerance(d)) || !InDomain(x)) return false;
  *m = x;
  return true;
}

bool LensDistortion::UndistortEquidistant(const Eigen::Vector2d& d, Eigen::Vector2d* m) const {
  // theta_d is increasing on [0, max_theta): bracket theta_d(theta) = |d| and
  // solve by Newton's method, falling back to bisection.
  const double target = d.norm();
  if (target == 0.0) {
    *m = d;
    return true;
  }
  double lo = 0.0;
  double hi = max_theta_;
  if (!(ThetaD(k_, hi, nullptr) > target)) return false;
  double theta = std::min(target, 0.5 * (lo + hi));
  for (int i = 0; i < kMaxNewtonIterations; ++i) {
    double slope = 0.0;
    const double f = ThetaD(k_, theta, &slope) - target;
    (f < 0.0 ? lo : hi) = theta;
    if (std::abs(f) <= 1e-15 * std::max(1.0, target)) break;
    double next = theta - f / slope;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    theta = next;
  }
  const double r = std::tan(theta);
  const Eigen::Vector2d x = d * (r / target);
  if (!InDomain(x) || !((Distort(x) - d).norm() <= Tolerance(d))) return false;
  *m = x;
  return true;
}

}  // namespace obslam
