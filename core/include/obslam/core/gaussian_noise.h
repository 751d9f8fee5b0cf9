#ifndef OBSLAM_CORE_GAUSSIAN_NOISE_H_
#define OBSLAM_CORE_GAUSSIAN_NOISE_H_

// Seeded standard-normal draws that are the same bit for bit on every
// platform: std::mt19937_64 (fully specified by the C++ standard) feeding
// the Marsaglia polar method written out here (std::normal_distribution's
// algorithm is left to each standard library).

#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace obslam {

class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) : engine_(seed) {}

  // One N(0, 1) draw.
  double Standard() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u;
    double v;
    double s;
    do {
      u = 2.0 * Uniform() - 1.0;
      v = 2.0 * Uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    has_spare_ = true;
    return u * m;
  }

  // sigma * N(0, I_3).
  Eigen::Vector3d Vector3(double sigma) {
    const double x = Standard();
    const double y = Standard();
    const double z = Standard();
    return sigma * Eigen::Vector3d(x, y, z);
  }

  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace obslam

#endif  // OBSLAM_CORE_GAUSSIAN_NOISE_H_
