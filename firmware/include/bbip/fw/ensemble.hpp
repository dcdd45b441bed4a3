// The ensemble: one sub-ensemble of members per class, each member a state (phase, phase
// velocity, the weights of every DoF; blob::state), and the predict step (paper Sec. III-B).
//
// Members are rows (member-major, each member's state contiguous), so the big products of the
// update run over contiguous state with serial sums over members: vectorised across the state
// and bit-identical on every SIMD width (DESIGN.md section 8). Each row is padded with zeros to
// whole vectors (kStride), which the products read and write like the state and nothing else
// reads.
#pragma once

#include <cstdint>

#include "bbip/blob/format.hpp"
#include "bbip/blob/verify.hpp"
#include "bbip/detmath.hpp"
#include "bbip/fw/gaussian.hpp"
#include "bbip/fw/lanes.hpp"
#include "bbip/fw/rng.hpp"

namespace bbip::fw {

template <typename Shape, typename Scalar>
class Ensemble {
 public:
  static constexpr int kPhase = blob::state::kPhase;
  static constexpr int kVelocity = blob::state::kPhaseVelocity;
  static constexpr int kStride = Lanes<Scalar>::padded(Shape::kMaxState);  // a row's length

  void load(const Shape& sh, const blob::ModelView& view) {
    // Q = q [[1/4, 1/2], [1/2, 1]] is rank one: noise = sqrt(q) z (1/2, 1).
    q_sqrt_ = detmath::sqrt(static_cast<Scalar>(view.process_noise(1, 1)));
    // A hug only moves forward, and not much faster than the fastest demos: the phase velocity
    // is kept in [0, 3 x the class's mean demo velocity] after every update.
    for (int c = 0; c < sh.classes(); ++c) {
      vmax_[c] = Scalar(3) * static_cast<Scalar>(view.priors(static_cast<std::uint32_t>(c),
                                                             blob::prior::kVelocityMean));
    }
  }

  // The prior ensemble, read from the blob.
  void reset(const Shape& sh, const blob::ModelView& view) {
    for (int c = 0; c < sh.classes(); ++c) {
      const int off = sh.offset(c);
      for (int j = 0; j < sh.members(c); ++j) {
        for (int s = 0; s < sh.state(); ++s) {
          X_[off + j][s] = static_cast<Scalar>(
              view.ensemble[c](static_cast<std::uint32_t>(j), static_cast<std::uint32_t>(s)));
        }
        for (int s = sh.state(); s < kStride; ++s)
          X_[off + j][s] = Scalar(0);
      }
    }
  }

  // Every member of every class (also the unlikely ones): phase += phase velocity, process noise
  // from the seeded generator, phase clipped to [0, 1].
  void predict(const Shape& sh, Rng& rng) {
    rng.normals(noise_, sh.members());
    for (int j = 0; j < sh.members(); ++j) {
      Scalar* x = X_[j];
      const Scalar z = q_sqrt_ * noise_[j];
      Scalar phase = x[kPhase] + x[kVelocity] + Scalar(0.5) * z;
      x[kVelocity] = x[kVelocity] + z;
      x[kPhase] = clamp(phase, Scalar(0), Scalar(1));
    }
  }

  // After an update of class c: phase in [0, 1], phase velocity in [0, 3 x its mean].
  void bound(int c, Scalar* x) const {
    x[kPhase] = clamp(x[kPhase], Scalar(0), Scalar(1));
    x[kVelocity] = clamp(x[kVelocity], Scalar(0), vmax_[c]);
  }

  // sum[i] = the sum of member(j)[first + i] over the n members j from off, in order, for
  // i < count: K vectors of entries side by side in registers while the members go by (each row
  // read once per K vectors); a last part vector whole where the row's padding allows.
  void column_sums(int off, int n, int first, int count, Scalar* sum) const {
    int i0 = 0;
    for (; i0 + kSumVectors * kLanes <= count; i0 += kSumVectors * kLanes)
      column_sums<kSumVectors>(off, n, first + i0, sum + i0);
    // The vectors left: four, two and one side by side where there are vectors (without them,
    // on the Cortex-M7, one at a time took fewer instructions).
    if (kLanes > 1 && i0 + 4 * kLanes <= count) {
      column_sums<4>(off, n, first + i0, sum + i0);
      i0 += 4 * kLanes;
    }
    if (kLanes > 1 && i0 + 2 * kLanes <= count) {
      column_sums<2>(off, n, first + i0, sum + i0);
      i0 += 2 * kLanes;
    }
    for (; i0 + kLanes <= count; i0 += kLanes)
      column_sums<1>(off, n, first + i0, sum + i0);
    if (i0 < count && first + i0 + kLanes <= kStride) {  // the last part vector, in the row
      Scalar last[kLanes];
      column_sums<1>(off, n, first + i0, last);
      for (; i0 < count; ++i0)
        sum[i0] = last[i0 % kLanes];
    }
    for (; i0 < count; ++i0) {
      Scalar acc = Scalar(0);
      for (int j = 0; j < n; ++j)
        acc += X_[off + j][first + i0];
      sum[i0] = acc;
    }
  }

  Scalar* member(int j) { return X_[j]; }
  const Scalar* member(int j) const { return X_[j]; }

 private:
  using L = Lanes<Scalar>;
  using V = typename L::V;
  static constexpr int kLanes = L::kCount;
  static constexpr int kSumVectors = 8;  // column sums side by side (16 SIMD registers on SSE2)

  template <int K>
  void column_sums(int off, int n, int first, Scalar* sum) const {
    V acc[K] = {};
    for (int j = 0; j < n; ++j) {
      const Scalar* x = X_[off + j] + first;
      for (int k = 0; k < K; ++k)
        acc[k] += L::load(x + k * kLanes);
    }
    for (int k = 0; k < K; ++k)
      L::store(sum + k * kLanes, acc[k]);
  }

  alignas(kVectorAlign<Scalar>) Scalar X_[Shape::kMaxMembers][kStride] = {};
  alignas(kVectorAlign<Scalar>)
      Scalar noise_[Shape::kMaxMembers] = {};  // this predict's standard normal draws
  Scalar vmax_[Shape::kMaxClasses] = {};
  Scalar q_sqrt_ = Scalar(0);
};

}  // namespace bbip::fw
