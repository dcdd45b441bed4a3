// Blends of two classes as hypotheses of the prior predictive evidence
// (FilterConfig::class_blend_levels; the paper, Sec. I: an interaction can be a blend of discrete
// ones, and a person who changes hug passes through them). For every class pair (a, b) and
// alpha = l / (L + 1), l = 1..L: the frame's likelihood under
// N((1 - alpha) m_a + alpha m_b, (1 - alpha)^2 C_a + alpha^2 C_b + N). Blends and pure classes
// each have prior 1/2 (a pair's share in proportion to pi_a pi_b); a blend's posterior goes to a
// and b as (1 - alpha, alpha).
#pragma once

#include "bbip/detmath.hpp"
#include "bbip/fw/filter_types.hpp"
#include "bbip/fw/gaussian.hpp"
#include "bbip/fw/prior_predictive.hpp"

namespace bbip::fw {

template <typename Shape, typename Scalar>
class ClassBlends {
  static constexpr int kC = Shape::kMaxClasses;
  static constexpr int kDo = Shape::kMaxObserved;
  static constexpr int kPairs = kC * (kC - 1) / 2;
  static constexpr int kH = kC + kPairs * kMaxClassBlendLevels;  // most hypotheses

 public:
  // `on`: the prior predictive evidence is in use; prior[c] and log_prior[c] the class priors.
  void configure(const Shape& sh, const FilterConfig& config, bool on, const Scalar* prior,
                 const Scalar* log_prior) {
    levels_ = 0;
    if (!on || config.class_blend_levels <= 0) return;
    levels_ = config.class_blend_levels < kMaxClassBlendLevels ? config.class_blend_levels
                                                               : kMaxClassBlendLevels;
    // Pure classes: log(1/2) + log pi_c; the blends of pair (a, b): log(1/2) + log(pi_a pi_b
    // / sum over pairs of pi_a pi_b) - log L. A zero prior rules its pairs out.
    Scalar pair_sum = Scalar(0);
    for (int a = 0; a < sh.classes(); ++a) {
      for (int b = a + 1; b < sh.classes(); ++b)
        pair_sum += prior[a] * prior[b];
    }
    const Scalar half = detmath::log(Scalar(0.5));
    const Scalar per_level = detmath::log(static_cast<Scalar>(levels_));
    int pr = 0;
    for (int a = 0; a < sh.classes(); ++a) {
      for (int b = a + 1; b < sh.classes(); ++b, ++pr) {
        const Scalar w = prior[a] * prior[b];
        log_pair_prior_[pr] = w > Scalar(0) && pair_sum > Scalar(0)
                                  ? half + detmath::log(w / pair_sum) - per_level
                                  : Scalar(-1e30);
      }
    }
    for (int c = 0; c < sh.classes(); ++c)
      log_pure_prior_[c] = half + log_prior[c];
  }

  int levels() const { return levels_; }  // 0: pure classes only

  // The posterior over the pure classes and the blends, given to the classes: q[c] (unnormalised)
  // and their sum. `e` is the evidence frame. A blend whose covariance cannot be factored is
  // ruled out, never the frame.
  Scalar posterior(const Shape& sh, const PriorPredictive<Shape, Scalar>& pp, const Scalar* e,
                   Scalar* q) const {
    Scalar lg[kH];
    lg[0] = Scalar(-1e30);  // overwritten below; the compiler cannot see there is a class
    Scalar share[kH];       // of class first[h]; the rest goes to second[h]
    int first[kH], second[kH];
    int nh = 0;
    for (int c = 0; c < sh.classes(); ++c, ++nh) {
      lg[nh] = log_pure_prior_[c] + pp.loglik(c);
      share[nh] = Scalar(1);
      first[nh] = c;
      second[nh] = c;
    }
    int pr = 0;
    for (int a = 0; a < sh.classes(); ++a) {
      for (int b = a + 1; b < sh.classes(); ++b, ++pr) {
        for (int l = 1; l <= levels_; ++l, ++nh) {
          const Scalar al = static_cast<Scalar>(l) / static_cast<Scalar>(levels_ + 1);
          Scalar ll = Scalar(0);
          const bool ok = blend_loglik(sh, pp, a, b, al, e, &ll);
          lg[nh] = ok ? log_pair_prior_[pr] + ll : Scalar(-1e30);
          share[nh] = Scalar(1) - al;
          first[nh] = a;
          second[nh] = b;
        }
      }
    }
    Scalar ex[kH];
    const Scalar sum = shifted_exp(lg, nh, ex);
    for (int c = 0; c < sh.classes(); ++c)
      q[c] = Scalar(0);
    for (int h = 0; h < nh; ++h) {
      q[first[h]] += ex[h] * share[h];
      if (second[h] != first[h]) q[second[h]] += ex[h] * (Scalar(1) - share[h]);
    }
    return sum;
  }

 private:
  // log N(e; (1 - al) m_a + al m_b, (1 - al)^2 C_a + al^2 C_b + N) + const; false if it cannot
  // be factored.
  static bool blend_loglik(const Shape& sh, const PriorPredictive<Shape, Scalar>& pp, int a, int b,
                           Scalar al, const Scalar* e, Scalar* ll) {
    const Scalar ua = (Scalar(1) - al) * (Scalar(1) - al), ub = al * al;
    Scalar A[kDo][kDo];
    Scalar m[kDo];
    for (int i = 0; i < sh.observed(); ++i) {
      m[i] = (Scalar(1) - al) * pp.mean(a)[i] + al * pp.mean(b)[i];
      for (int j = 0; j < sh.observed(); ++j)
        A[i][j] = ua * pp.cov(a)[i][j] + ub * pp.cov(b)[i][j] + pp.noise()[i][j];
    }
    return gaussian_loglik(A, sh.observed(), m, e, ll);
  }

  int levels_ = 0;
  Scalar log_pair_prior_[kPairs > 0 ? kPairs : 1] = {};
  Scalar log_pure_prior_[kC] = {};
};

}  // namespace bbip::fw
