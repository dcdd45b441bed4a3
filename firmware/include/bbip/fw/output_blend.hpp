// The outputs of a tick: the controlled DoFs blended over classes (the probability-weighted mean
// of each class's mean prediction at its mean phase plus a look-ahead), and the phase, phase
// velocity, phase spread and class probabilities.
#pragma once

#include <cstddef>

#include "bbip/blob/format.hpp"
#include "bbip/detmath.hpp"
#include "bbip/fw/basis.hpp"
#include "bbip/fw/class_posterior.hpp"
#include "bbip/fw/ensemble.hpp"
#include "bbip/fw/filter_types.hpp"
#include "bbip/fw/gaussian.hpp"

namespace bbip::fw {

template <typename Shape, typename Scalar>
class OutputBlend {
  static constexpr int kPhase = blob::state::kPhase;
  static constexpr int kVelocity = blob::state::kPhaseVelocity;

 public:
  // The blended outputs into *out (when not null); false if anything is non-finite.
  bool compute(const Shape& sh, const Ensemble<Shape, Scalar>& ens,
               const Basis<Shape, Scalar>& basis, const ClassPosterior<Shape, Scalar>& posterior,
               float lookahead_ticks, FilterOutput<Shape, Scalar>* out) {
    FilterOutput<Shape, Scalar> o{};
    Scalar phase_mean[Shape::kMaxClasses], vel_mean[Shape::kMaxClasses], spread[Shape::kMaxClasses];
    const int nw = sh.controlled() * sh.basis();
    const int first = blob::state::weight(sh.observed(), 0, sh.basis());
    for (int c = 0; c < sh.classes(); ++c) {
      const int off = sh.offset(c);
      const int n = sh.members(c);
      Scalar ph = Scalar(0), vel = Scalar(0);
      for (int j = 0; j < n; ++j) {
        ph += ens.member(off + j)[kPhase];
        vel += ens.member(off + j)[kVelocity];
      }
      ph /= static_cast<Scalar>(n);
      vel /= static_cast<Scalar>(n);
      Scalar var = Scalar(0);
      for (int j = 0; j < n; ++j) {
        const Scalar d = ens.member(off + j)[kPhase] - ph;
        var += d * d;
      }
      phase_mean[c] = ph;
      vel_mean[c] = vel;
      spread[c] = detmath::sqrt(var / static_cast<Scalar>(n - 1));
      Scalar at = ph + vel * static_cast<Scalar>(lookahead_ticks);
      at = clamp(at, Scalar(0), Scalar(1));
      Scalar phi[Shape::kMaxBasis];
      basis.at(sh, at, phi);
      // Mean controlled weights: each summed over the members in order.
      const Scalar* wm = wmean_;
      ens.column_sums(off, n, first, nw, wmean_);
      const Scalar p = posterior.probability(c);
      for (int d = 0; d < sh.controlled(); ++d) {
        Scalar acc = Scalar(0);
        for (int b = 0; b < sh.basis(); ++b)
          acc += phi[b] * (wm[d * sh.basis() + b] / static_cast<Scalar>(n));
        o.controlled[static_cast<std::size_t>(d)] += p * acc;
      }
    }
    for (int c = 0; c < sh.classes(); ++c) {
      const Scalar p = posterior.probability(c);
      o.class_probability[static_cast<std::size_t>(c)] = p;
      o.phase += p * phase_mean[c];
      o.phase_velocity += p * vel_mean[c];
      o.phase_spread += p * spread[c];
    }
    bool ok = finite(o.phase) && finite(o.phase_velocity) && finite(o.phase_spread);
    for (int d = 0; d < sh.controlled(); ++d)
      ok = ok && finite(o.controlled[static_cast<std::size_t>(d)]);
    if (out != nullptr) *out = o;
    return ok;
  }

 private:
  static constexpr int kWeights = Shape::kMaxControlled * Shape::kMaxBasis;
  alignas(kVectorAlign<Scalar>) Scalar wmean_[kWeights > 0 ? kWeights : 1] = {};
};

}  // namespace bbip::fw
