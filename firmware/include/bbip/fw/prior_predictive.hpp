// The prior predictive class evidence (FilterConfig::class_evidence = kPriorPredictive;
// docs/runtime.md, "One tick", step 4): per class c, log N(e; m_c, C_c + N) up to a constant common
// to all classes. e is the evidence frame (frame_lookahead.hpp); m_c and C_c are the mean and
// covariance over c's members j of the observed DoFs of member j's *training demo* (the blob's
// prior weights, read in place) at member j's *current* phase, or extrapolated from there like
// the frame ahead; N the model's evidence noise (ENOI; R for a format 1.0 blob). The spread of
// the members' phases is in C_c, so an unsure phase widens the class's prediction.
#pragma once

#include <cstdint>

#include "bbip/blob/format.hpp"
#include "bbip/blob/verify.hpp"
#include "bbip/fw/basis.hpp"
#include "bbip/fw/ensemble.hpp"
#include "bbip/fw/frame_lookahead.hpp"
#include "bbip/fw/gaussian.hpp"
#include "bbip/fw/lanes.hpp"
#include "bbip/fw/member_dots.hpp"

namespace bbip::fw {

template <typename Shape, typename Scalar>
class PriorPredictive {
  static constexpr int kDo = Shape::kMaxObserved;
  static constexpr int kB = Shape::kMaxBasis;
  static constexpr int kPhase = blob::state::kPhase;
  static constexpr int kVelocity = blob::state::kPhaseVelocity;

 public:
  void load(const Shape& sh, const blob::ModelView& view) {
    const bool have = !view.evidence_noise.empty();
    for (int i = 0; i < sh.observed(); ++i) {
      for (int j = 0; j < sh.observed(); ++j) {
        const auto ii = static_cast<std::uint32_t>(i), jj = static_cast<std::uint32_t>(j);
        N_[i][j] = static_cast<Scalar>(have ? view.evidence_noise(ii, jj)
                                            : view.measurement_noise(ii, jj));
      }
    }
  }

  // Class c's m_c, C_c and log-likelihood of the evidence frame of y. `member_basis` holds the
  // basis values at each member's phase, member j's value b at member_basis[b * stride + j]
  // (EnkfUpdate). False when the numbers are broken.
  bool evaluate(const Shape& sh, int c, const blob::ModelView& view,
                const Ensemble<Shape, Scalar>& ens, const Basis<Shape, Scalar>& basis,
                const Scalar* member_basis, int stride, const FrameLookahead<Shape, Scalar>& ahead,
                const Scalar* y) {
    using B = MemberBlock<Scalar>;
    using BV = typename B::V;
    constexpr int kK = B::kMembers;
    const int off = sh.offset(c);
    const int n = sh.members(c);
    const int nb = sh.basis();
    const blob::ArrayView<float>& prior = view.ensemble[c];
    // The look-ahead's basis values are computed on every tick, also while its window fills
    // (after the start or a gap) and they go unused: the same work on every update tick.
    const Scalar span = ahead.span();
    basis.at_members(
        sh, n,
        [&](int j) {
          const Scalar* x = ens.member(off + j);
          return clamp(x[kPhase] - span * x[kVelocity], Scalar(0), Scalar(1));
        },
        past_, kPastStride);
    // A block of members at a time (member_dots.hpp): the basis values that read each one's demo,
    // then its demo's observed DoFs. The basis values that read a member's demo where the frame
    // ahead reads the person: a straight line through the demo at the member's phase and k ticks
    // before it, T ticks on: (1 + T / k) phi(phase) - (T / k) phi(phase - k x phase velocity)
    // (`past`, clamped to [0, 1]). Demo observations are linear in the basis values, so this is
    // the demo extrapolated. Until the look-ahead has its frames the gain is 0, and the same
    // operations give phi(phase) exactly (1 x phi - 0 x past, past finite and >= 0): the same
    // work on every update tick.
    const Scalar g = ahead.ahead() ? ahead.gain() : Scalar(0);
    BV now_gain, past_gain;
    B::splat(Scalar(1) + g, now_gain);
    B::splat(g, past_gain);
    const std::uint32_t first = static_cast<std::uint32_t>(blob::state::weight(0, 0, nb));
    for (int j0 = 0; j0 < n; j0 += kK) {
      const int count = n - j0 < kK ? n - j0 : kK;
      const unsigned char* rows[kK];
      for (int k = 0; k < kK; ++k)
        rows[k] = prior.bytes(static_cast<std::uint32_t>(j0 + (k < count ? k : 0)), first);
      BV phi[kB], d[kDo];
      for (int b = 0; b < nb; ++b) {
        BV now, past;
        B::load(member_basis + b * stride + off + j0, now);
        B::load(past_ + b * kPastStride + j0, past);
        phi[b] = now_gain * now - past_gain * past;
      }
      member_dots<Scalar, float>(sh.observed(), nb, rows, phi, d);
      member_rows<Scalar>(sh.observed(), count, d, D_[j0], Lanes<Scalar>::padded(kDo));
    }
    Scalar sum[kDo];
    row_sum(D_, n, sh.observed(), sum);
    const Scalar(*none)[kDo] = nullptr;                            // nothing added
    centred_covariance(D_, n, sh.observed(), sum, none, cov_[c]);  // sum becomes the mean
    Scalar Sm[kDo][kDo];
    for (int a = 0; a < sh.observed(); ++a) {
      mean_[c][a] = sum[a];
      for (int b = 0; b < sh.observed(); ++b)
        Sm[a][b] = cov_[c][a][b] + N_[a][b];
    }
    return gaussian_loglik(Sm, sh.observed(), sum, ahead.frame(y), &loglik_[c]);
  }

  Scalar loglik(int c) const { return loglik_[c]; }
  const Scalar (&mean(int c) const)[kDo] { return mean_[c]; }
  const Scalar (&cov(int c) const)[kDo][kDo] { return cov_[c]; }  // without N
  const Scalar (&noise() const)[kDo][kDo] { return N_; }

 private:
  // Whole vectors of members past the last, in the width of the vectors and of member_dots().
  static constexpr int kPastStride = Shape::kMaxClassMembers + kMemberLanes<Scalar>;

  Scalar N_[kDo][kDo] = {};
  // The members' demo observations; rows of whole vectors (centred_covariance).
  alignas(kVectorAlign<Scalar>) Scalar D_[Shape::kMaxClassMembers][Lanes<Scalar>::padded(kDo)] = {};
  alignas(kVectorAlign<Scalar>)
      Scalar past_[kB * kPastStride] = {};  // basis values k ticks before each member, b-major
  Scalar mean_[Shape::kMaxClasses][kDo] = {};
  Scalar cov_[Shape::kMaxClasses][kDo][kDo] = {};
  Scalar loglik_[Shape::kMaxClasses] = {};
};

}  // namespace bbip::fw
