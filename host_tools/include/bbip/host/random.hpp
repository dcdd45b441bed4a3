// The host's one seeded random stream (simulator, trainer): mt19937_64 with our own uniform,
// normal and index draws, since std::shuffle and the std distributions are not specified bit for
// bit across standard libraries and the datasets and models must be. The firmware's filter noise
// is fw::Rng (firmware/include/bbip/fw/rng.hpp); both expand seeds with fw::splitmix64.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bbip/fw/rng.hpp"

namespace bbip::host {

// FNV-1a of `name`, from `basis` (1469598103934665603, the FNV offset, by default).
inline std::uint64_t name_hash(const std::string& name,
                               std::uint64_t basis = 1469598103934665603ull) {
  std::uint64_t h = basis;
  for (const unsigned char ch : name)
    h = (h ^ ch) * 1099511628211ull;
  return h;
}

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : eng_(seed) {}
  std::uint64_t bits() { return eng_(); }
  double uniform() { return static_cast<double>(eng_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // N(0, sd^2) by Box-Muller, one draw per call (two uniforms).
  double normal(double sd = 1.0) {
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return sd * std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  int integer(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(uniform() * static_cast<double>(hi - lo + 1));
  }
  // Fisher-Yates.
  template <typename T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) {
      const auto j = static_cast<std::size_t>(eng_() % i);
      std::swap(v[i - 1], v[j]);
    }
  }

 private:
  std::mt19937_64 eng_;
};

}  // namespace bbip::host
