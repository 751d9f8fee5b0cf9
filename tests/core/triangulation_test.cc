#include "obslam/core/triangulation.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "test_utils.h"

namespace obslam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Rays from each centre through m.
std::vector<TriangulationRay> RaysTo(const Eigen::Vector3d& m_n, const std::vector<Eigen::Vector3d>& centres_n) {
  std::vector<TriangulationRay> rays;
  for (const Eigen::Vector3d& o_n : centres_n) rays.push_back({o_n, (m_n - o_n).normalized()});
  return rays;
}

// Each direction turned by angular noise of sigma [rad] per axis normal to it.
void AddAngularNoise(double sigma, std::mt19937& rng, std::vector<TriangulationRay>* rays) {
  std::normal_distribution<double> g(0.0, 1.0);
  for (TriangulationRay& ray : *rays) {
    const Eigen::Vector3d n(g(rng), g(rng), g(rng));
    ray.u_n = (ray.u_n + sigma * (n - ray.u_n * ray.u_n.dot(n))).normalized();
  }
}

// sum_i sin^2(angle(u_i, x - o_i)), written independently of the library.
double AngularCost(const std::vector<TriangulationRay>& rays, const Eigen::Vector3d& x_n) {
  double cost = 0.0;
  for (const TriangulationRay& ray : rays) {
    cost += ray.u_n.normalized().cross((x_n - ray.o_n).normalized()).squaredNorm();
  }
  return cost;
}

Eigen::Vector3d AngularCostGradient(const std::vector<TriangulationRay>& rays, const Eigen::Vector3d& x_n,
                                    double h) {
  return testing::NumericJacobian(
             [&](const Eigen::VectorXd& x) { return Eigen::VectorXd::Constant(1, AngularCost(rays, x)); }, x_n, h)
      .transpose();
}

double ExactParallax(const std::vector<TriangulationRay>& rays) {
  double largest = 0.0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    for (std::size_t j = i + 1; j < rays.size(); ++j) {
      const Eigen::Vector3d a = rays[i].u_n.normalized(), b = rays[j].u_n.normalized();
      largest = std::max(largest, std::atan2(a.cross(b).norm(), a.dot(b)));
    }
  }
  return largest;
}

bool StartsWith(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

TEST(Triangulation, NoiseFreeRaysRecoverThePoint) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> distance(2.0, 40.0);
  std::uniform_int_distribution<int> count(2, 30);
  for (int trial = 0; trial < 200; ++trial) {
    // A point far from the origin, cameras around it.
    const Eigen::Vector3d m_n(300.0 * g(rng), 300.0 * g(rng), 50.0 * g(rng));
    std::vector<Eigen::Vector3d> centres;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      centres.push_back(m_n - distance(rng) * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
    }
    std::vector<TriangulationRay> rays = RaysTo(m_n, centres);
    rays[0].u_n *= 3.7;  // directions need not be unit
    const StatusOr<TriangulatedPoint> point = TriangulatePoint(rays);
    ASSERT_TRUE(point.ok()) << "trial " << trial << ": " << point.status().message();
    EXPECT_LE((point.value().m_n - m_n).norm(), 1e-9 * m_n.norm()) << "trial " << trial;
    EXPECT_LT(point.value().max_angle_error_rad, 1e-9);
    EXPECT_GT(point.value().min_depth_m, 0.0);
    EXPECT_GT(point.value().condition, 0.0);
    EXPECT_LE(point.value().condition, 2.0 / 3.0 + 1e-15);
    EXPECT_DOUBLE_EQ(point.value().parallax_rad, ExactParallax(rays));
  }
}

TEST(Triangulation, TwoIntersectingRaysAreExact) {
  const Eigen::Vector3d m_n(4.0, -3.0, 12.0);
  const std::vector<TriangulationRay> rays = RaysTo(m_n, {{-1.0, 0.5, 0.0}, {2.0, 0.0, 1.0}});
  const StatusOr<TriangulatedPoint> point = TriangulatePoint(rays);
  ASSERT_TRUE(point.ok()) << point.status().message();
  EXPECT_LT((point.value().m_n - m_n).norm(), 1e-13 * m_n.norm());
  const double t = std::acos(rays[0].u_n.dot(rays[1].u_n));
  EXPECT_NEAR(point.value().parallax_rad, t, 1e-12);
  // Two rays at angle t: lambda_min(P_1 + P_2) / 2 = sin^2(t / 2).
  EXPECT_NEAR(point.value().condition, std::pow(std::sin(t / 2.0), 2), 1e-14);
  EXPECT_NEAR(point.value().min_depth_m, std::min((m_n - rays[0].o_n).norm(), (m_n - rays[1].o_n).norm()), 1e-12);
}

// Two skew lines symmetric under the half turn about the z axis, with the
// common perpendicular from (0, h, 10) to (0, -h, 10).
TEST(Triangulation, TwoSkewRaysGiveTheMidpointThenTheAngularOptimum) {
  const double h = 0.2;
  const std::vector<TriangulationRay> rays = {{{-1.0, h, 0.0}, {1.0, 0.0, 10.0}}, {{1.0, -h, 0.0}, {-1.0, 0.0, 10.0}}};
  TriangulationOptions linear_only;
  linear_only.max_gauss_newton_iterations = 0;
  const StatusOr<TriangulatedPoint> midpoint = TriangulatePoint(rays, linear_only);
  ASSERT_TRUE(midpoint.ok()) << midpoint.status().message();
  EXPECT_TRUE(testing::MatricesNear(midpoint.value().m_n, Eigen::Vector3d(0.0, 0.0, 10.0), 1e-14));
  EXPECT_EQ(midpoint.value().gauss_newton_iterations, 0);

  const StatusOr<TriangulatedPoint> refined = TriangulatePoint(rays);
  ASSERT_TRUE(refined.ok()) << refined.status().message();
  const Eigen::Vector3d x = refined.value().m_n;
  // On the symmetry axis, with a lower angular error and zero gradient.
  EXPECT_NEAR(x.x(), 0.0, 1e-12);
  EXPECT_NEAR(x.y(), 0.0, 1e-12);
  EXPECT_GE(refined.value().gauss_newton_iterations, 1);
  EXPECT_LT(AngularCost(rays, x), AngularCost(rays, midpoint.value().m_n));
  EXPECT_LT(AngularCostGradient(rays, x, 1e-5).norm(),
            1e-6 * AngularCostGradient(rays, midpoint.value().m_n, 1e-5).norm());
}

TEST(Triangulation, GaussNewtonReachesAStationaryPointOfTheAngularError) {
  std::mt19937 rng(12);
  std::normal_distribution<double> g(0.0, 1.0);
  TriangulationOptions linear_only;
  linear_only.max_gauss_newton_iterations = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d m_n(10.0 * g(rng), 10.0 * g(rng), 30.0);
    std::vector<Eigen::Vector3d> centres;
    for (int i = 0; i < 8; ++i) centres.push_back({5.0 * g(rng), 5.0 * g(rng), 2.0 * g(rng)});
    std::vector<TriangulationRay> rays = RaysTo(m_n, centres);
    AddAngularNoise(2e-3, rng, &rays);
    const StatusOr<TriangulatedPoint> linear = TriangulatePoint(rays, linear_only);
    const StatusOr<TriangulatedPoint> refined = TriangulatePoint(rays);
    ASSERT_TRUE(linear.ok() && refined.ok()) << refined.status().message();
    const double h = 1e-5 * m_n.norm();
    EXPECT_LE(AngularCost(rays, refined.value().m_n), AngularCost(rays, linear.value().m_n));
    EXPECT_LT(AngularCostGradient(rays, refined.value().m_n, h).norm(),
              1e-4 * AngularCostGradient(rays, linear.value().m_n, h).norm())
        << "trial " << trial;
  }
}

// Root-mean-square position error over Monte-Carlo trials of N cameras evenly
// spaced on a baseline along x, centred below a point at height z, with
// angular noise sigma; the parallax of the end cameras is t.
double RmsError(int n, double t, double z, double sigma, std::mt19937& rng) {
  const Eigen::Vector3d m_n(0.0, 0.0, z);
  const double baseline = 2.0 * z * std::tan(t / 2.0);
  std::vector<Eigen::Vector3d> centres;
  for (int i = 0; i < n; ++i) centres.push_back({baseline * (static_cast<double>(i) / (n - 1) - 0.5), 0.0, 0.0});
  const int trials = 400;
  double sum = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<TriangulationRay> rays = RaysTo(m_n, centres);
    AddAngularNoise(sigma, rng, &rays);
    const StatusOr<TriangulatedPoint> point = TriangulatePoint(rays);
    EXPECT_TRUE(point.ok()) << point.status().message();
    if (point.ok()) sum += (point.value().m_n - m_n).squaredNorm();
  }
  return std::sqrt(sum / trials);
}

TEST(Triangulation, NoisyErrorShrinksWithMoreViewsAndMoreParallax) {
  std::mt19937 rng(13);
  const double z = 20.0, sigma = 1e-3;
  const double two_views = RmsError(2, 5.0 * kDeg, z, sigma, rng);
  const double forty_views = RmsError(40, 5.0 * kDeg, z, sigma, rng);
  const double wide = RmsError(2, 20.0 * kDeg, z, sigma, rng);
  // Two views: depth error sqrt(2) sigma z^2 / (b cos^2(t/2)) to first order
  // (each ray's in-plane angle moves the intersection along the other ray);
  // the lateral error, sigma z / sqrt(2) per axis, adds in quadrature.
  const double t = 5.0 * kDeg;
  const double b = 2.0 * z * std::tan(t / 2.0);
  const double depth = std::sqrt(2.0) * sigma * z * z / (b * std::pow(std::cos(t / 2.0), 2));
  const double predicted = std::sqrt(depth * depth + sigma * sigma * z * z);
  EXPECT_NEAR(two_views / predicted, 1.0, 0.1) << "rms " << two_views << " m, predicted " << predicted << " m";
  // 40 views on the same baseline: sum (x_i - mean)^2 grows from b^2 / 2 to
  // 3.5 b^2, the depth error by sqrt(1 / 7) = 0.38.
  EXPECT_LT(forty_views, 0.5 * two_views) << forty_views << " vs " << two_views;
  // 20 deg instead of 5: the baseline grows 4x, the depth error shrinks to 0.26.
  EXPECT_LT(wide, 0.35 * two_views) << wide << " vs " << two_views;
}

TEST(Triangulation, ParallelRaysAreRefused) {
  const Eigen::Vector3d u(0.3, -0.1, 1.0);
  const StatusOr<TriangulatedPoint> parallel = TriangulatePoint({{{0, 0, 0}, u}, {{1, 0, 0}, u}, {{0, 2, 0}, u}});
  ASSERT_FALSE(parallel.ok());
  EXPECT_TRUE(StartsWith(parallel.status().message(), "parallax: 0 deg is below the minimum 1 deg"))
      << parallel.status().message();
  // 0.5 deg: refused by default, accepted with a lower minimum.
  const double z = 1.0 / std::tan(0.5 * kDeg);
  const std::vector<TriangulationRay> narrow = RaysTo({0.0, 0.0, z}, {{-0.5, 0.0, 0.0}, {0.5, 0.0, 0.0}});
  const StatusOr<TriangulatedPoint> refused = TriangulatePoint(narrow);
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(StartsWith(refused.status().message(), "parallax: 0.5 deg is below")) << refused.status().message();
  TriangulationOptions options;
  options.min_parallax_rad = 0.25 * kDeg;
  const StatusOr<TriangulatedPoint> accepted = TriangulatePoint(narrow, options);
  ASSERT_TRUE(accepted.ok()) << accepted.status().message();
  EXPECT_NEAR(accepted.value().m_n.z(), z, 1e-9 * z);
}

TEST(Triangulation, RaysAlongOneLineAreRefused) {
  // Cameras facing each other across the point: the rays are 179.4 deg apart.
  const Eigen::Vector3d m_n(5.0, 0.0, 0.0);
  std::vector<TriangulationRay> rays = RaysTo(m_n, {{0.0, 0.0, 0.0}, {10.0, 0.05, 0.0}});
  const StatusOr<TriangulatedPoint> facing = TriangulatePoint(rays);
  ASSERT_FALSE(facing.ok());
  EXPECT_TRUE(StartsWith(facing.status().message(), "parallax: the rays lie along nearly one line"))
      << facing.status().message();
  // A third camera off the line fixes the depth.
  rays.push_back({{5.0, 5.0, 0.0}, {0.0, -1.0, 0.0}});
  const StatusOr<TriangulatedPoint> fixed = TriangulatePoint(rays);
  ASSERT_TRUE(fixed.ok()) << fixed.status().message();
  EXPECT_LT((fixed.value().m_n - m_n).norm(), 1e-12 * m_n.norm());
}

TEST(Triangulation, PointBehindACameraIsRefused) {
  // Two diverging rays whose lines meet at (0, 0, -1), behind both cameras.
  const StatusOr<TriangulatedPoint> diverging =
      TriangulatePoint({{{-1.0, 0.0, 0.0}, {-1.0, 0.0, 1.0}}, {{1.0, 0.0, 0.0}, {1.0, 0.0, 1.0}}});
  ASSERT_FALSE(diverging.ok());
  EXPECT_TRUE(StartsWith(diverging.status().message(), "depth: the point is behind camera "))
      << diverging.status().message();
  // Every line through the point, the third camera looking away from it.
  const Eigen::Vector3d m_n(0.0, 0.0, 10.0);
  std::vector<TriangulationRay> rays = RaysTo(m_n, {{-1.0, 0.0, 0.0}, {1.0, 0.0, 0.0}});
  rays.push_back({{0.0, 0.0, 20.0}, {0.0, 0.0, 1.0}});
  const StatusOr<TriangulatedPoint> behind = TriangulatePoint(rays);
  ASSERT_FALSE(behind.ok());
  EXPECT_EQ(behind.status().message(), "depth: the point is behind camera 2 (depth -10 m along its ray)");
}

TEST(Triangulation, InvalidInputIsRefusedWithAMessage) {
  const TriangulationRay good_a{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}};
  const TriangulationRay good_b{{1.0, 0.0, 0.0}, {-0.1, 0.0, 1.0}};
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    std::vector<TriangulationRay> rays;
    const char* prefix;
  };
  const std::vector<Case> cases = {
      {{}, "rays: triangulation needs at least 2 rays, got 0"},
      {{good_a}, "rays: triangulation needs at least 2 rays, got 1"},
      {{good_a, {{nan, 0.0, 0.0}, {0.0, 0.0, 1.0}}}, "ray 1: the centre and direction must be finite"},
      {{{{0.0, 0.0, 0.0}, {inf, 0.0, 1.0}}, good_b}, "ray 0: the centre and direction must be finite"},
      {{good_a, good_b, {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}}, "ray 2: the direction has zero"},
      {{good_a, {{0.0, 0.0, 0.0}, {1e300, 1e300, 0.0}}}, "ray 1: the direction has zero (or overflowing)"},
  };
  for (const Case& c : cases) {
    const StatusOr<TriangulatedPoint> point = TriangulatePoint(c.rays);
    ASSERT_FALSE(point.ok()) << c.prefix;
    EXPECT_TRUE(StartsWith(point.status().message(), c.prefix)) << point.status().message();
  }
  for (double min_parallax : {0.0, -1.0, 1e-5, 2.0, nan}) {
    TriangulationOptions options;
    options.min_parallax_rad = min_parallax;
    const StatusOr<TriangulatedPoint> point = TriangulatePoint({good_a, good_b}, options);
    ASSERT_FALSE(point.ok()) << min_parallax;
    EXPECT_TRUE(StartsWith(point.status().message(), "options: min_parallax_rad must be in [1e-4, pi/2]"))
        << point.status().message();
  }
  TriangulationOptions options;
  options.max_gauss_newton_iterations = -1;
  const StatusOr<TriangulatedPoint> point = TriangulatePoint({good_a, good_b}, options);
  ASSERT_FALSE(point.ok());
  EXPECT_TRUE(StartsWith(point.status().message(), "options: max_gauss_newton_iterations")) << point.status().message();
}

TEST(Triangulation, ThousandRaysUseTheLinearTimeParallax) {
  std::mt19937 rng(14);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Vector3d m_n(120.0, -40.0, 15.0);
  for (int n : {kExactParallaxMaxRays, kExactParallaxMaxRays + 1, 1000}) {
    std::vector<Eigen::Vector3d> centres;
    // Cameras along a 40 m track 30 m from the point, 1 m of jitter.
    for (int i = 0; i < n; ++i) {
      const double along = 40.0 * (static_cast<double>(i) / n - 0.5);
      centres.push_back(m_n + Eigen::Vector3d(along + g(rng), -30.0 + g(rng), g(rng)));
    }
    const std::vector<TriangulationRay> rays = RaysTo(m_n, centres);
    const StatusOr<TriangulatedPoint> point = TriangulatePoint(rays);
    ASSERT_TRUE(point.ok()) << point.status().message();
    EXPECT_LE((point.value().m_n - m_n).norm(), 1e-9 * m_n.norm()) << n << " rays";
    const double exact = ExactParallax(rays);
    if (n <= kExactParallaxMaxRays) {
      EXPECT_DOUBLE_EQ(point.value().parallax_rad, exact);
    } else {
      // A real pair's angle: at most the exact maximum, at least half of it.
      EXPECT_LE(point.value().parallax_rad, exact + 1e-15) << n << " rays";
      EXPECT_GE(point.value().parallax_rad, 0.5 * exact) << n << " rays";
    }
  }
}

}  // namespace
}  // namespace obslam
