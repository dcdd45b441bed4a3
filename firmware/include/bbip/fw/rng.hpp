// Seeded deterministic random numbers for the filter (process noise, measurement perturbations).
//
// xoshiro128** (Blackman and Vigna): 32-bit state words, cheap on a Cortex-M, the same sequence
// on every target. Normal deviates by Box-Muller from 24-bit uniforms, through detmath, so a
// float and a double instantiation draw the same numbers up to rounding.
#pragma once

#include <cstdint>
#include <cstring>

#include "bbip/detmath.hpp"
#include "bbip/fw/lanes.hpp"

namespace bbip::fw {

// splitmix64 (Steele, Lea and Flood): a well-mixed 64-bit value from any 64-bit value.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    // The splitmix64 sequence from the seed fills the state (never all zero).
    for (int i = 0; i < 4; i += 2) {
      const std::uint64_t z = splitmix64(seed);
      seed += 0x9E3779B97F4A7C15ull;
      s_[i] = static_cast<std::uint32_t>(z);
      s_[i + 1] = static_cast<std::uint32_t>(z >> 32);
    }
    if ((s_[0] | s_[1] | s_[2] | s_[3]) == 0u) s_[0] = 1u;
    has_spare_ = false;
  }

  std::uint32_t next() { return step(s_); }

  // Uniform in (0, 1]: k / 2^24 for k in [1, 2^24], exact in float and double.
  template <typename T>
  T uniform() {
    return to_uniform<T>(next());
  }

  // Standard normal deviate; Box-Muller yields two per pair of uniforms.
  template <typename T>
  T normal() {
    T z;
    normals(&z, 1);
    return z;
  }

  // out[0..count): the next count standard normal deviates, the same as count calls of
  // normal(). Box-Muller in pairs (u1, u2 drawn in turn; r cos a first, then r sin a, kept as
  // the spare when count runs out), a vector of pairs at a time (bbip/fw/lanes.hpp).
  template <typename T>
  void normals(T* out, int count) {
    using L = Lanes<T>;
    constexpr int kK = L::kCount;
    int i = 0;
    if (has_spare_ && count > 0) {
      out[i++] = static_cast<T>(spare_);
      has_spare_ = false;
    }
    const int pairs = (count - i + 1) / 2;
    std::uint32_t s[4] = {s_[0], s_[1], s_[2], s_[3]};  // the state in registers while drawing
    using V = typename L::V;
    using DL = detmath::detail::Lane<V>;
    using I = typename DL::I;
    for (int p0 = 0; p0 < pairs; p0 += kK) {
      I k1[kK], k2[kK];  // the uniforms' numerators k in [1, 2^24]
      if (p0 + kK <= pairs) {
        for (int k = 0; k < kK; ++k) {
          k1[k] = numerator(step(s));
          k2[k] = numerator(step(s));
        }
      } else {
        for (int k = 0; k < kK; ++k) {
          const bool used = p0 + k < pairs;  // the lanes past the last pair draw nothing
          k1[k] = used ? numerator(step(s)) : I(1 << 24);
          k2[k] = used ? numerator(step(s)) : I(0);
        }
      }
      typename DL::IV i1, i2;
      std::memcpy(&i1, k1, sizeof i1);
      std::memcpy(&i2, k2, sizeof i2);
      const V scale = L::splat(T(kUniformStep));
      const V r = detmath::sqrt(L::splat(T(-2)) * detmath::log(DL::to_real(i1) * scale));
      const V a = L::splat(T(kTwoPi)) * (DL::to_real(i2) * scale);
      V sin_a, cos_a;
      detmath::sincos(a, &sin_a, &cos_a);
      T zc[kK], zs[kK];
      L::store(zc, r * cos_a);
      L::store(zs, r * sin_a);
      if (p0 + kK <= pairs && i + 2 * kK <= count) {
        for (int k = 0; k < kK; ++k) {
          out[i + 2 * k] = zc[k];
          out[i + 2 * k + 1] = zs[k];
        }
        i += 2 * kK;
        continue;
      }
      for (int k = 0; k < kK && p0 + k < pairs; ++k) {
        out[i++] = zc[k];
        if (i < count) {
          out[i++] = zs[k];
        } else {
          spare_ = static_cast<double>(zs[k]);
          has_spare_ = true;
        }
      }
    }
    for (int k = 0; k < 4; ++k)
      s_[k] = s[k];
  }

 private:
  static constexpr double kUniformStep = 0x1p-24;  // u = k / 2^24, exact in float and double
  static constexpr double kTwoPi = 6.283185307179586476925;

  // One xoshiro128** step of the state s.
  static std::uint32_t step(std::uint32_t (&s)[4]) {
    const std::uint32_t result = rotl(s[1] * 5u, 7) * 9u;
    const std::uint32_t t = s[1] << 9;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 11);
    return result;
  }
  template <typename T>
  static T to_uniform(std::uint32_t bits) {
    return static_cast<T>(numerator(bits)) * T(kUniformStep);
  }
  // k in [1, 2^24] from the top 24 bits: exact as a float, and signed (one conversion on x86).
  static std::int32_t numerator(std::uint32_t bits) {
    return static_cast<std::int32_t>((bits >> 8) + 1u);
  }

  static std::uint32_t rotl(std::uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }
  std::uint32_t s_[4] = {};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace bbip::fw
