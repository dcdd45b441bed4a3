// The class probabilities: this frame's posterior from the configured evidence (the LDA, the
// prior predictive, or the prior predictive with blends), low-passed over ticks
// (FilterConfig::class_smoothing_ticks): each update moves them a = 1 - exp(-1/tau) of the way
// to this frame's posterior. The look-ahead evidence reads the slope of the last frames, so the
// mocap noise in it makes the posterior jitter from tick to tick; 5 ticks (42 ms) takes that out
// at a small cost in switching error (docs/tuning.md).
#pragma once

#include <cstdint>

#include "bbip/blob/format.hpp"
#include "bbip/blob/verify.hpp"
#include "bbip/detmath.hpp"
#include "bbip/fw/class_blends.hpp"
#include "bbip/fw/filter_types.hpp"
#include "bbip/fw/gaussian.hpp"
#include "bbip/fw/lda_evidence.hpp"
#include "bbip/fw/prior_predictive.hpp"

namespace bbip::fw {

template <typename Shape, typename Scalar>
class ClassPosterior {
  static constexpr int kC = Shape::kMaxClasses;

 public:
  void load(const Shape& sh, const blob::ModelView& view, const FilterConfig& config) {
    evidence_ = config.class_evidence;
    for (int c = 0; c < sh.classes(); ++c) {
      prior_[c] =
          static_cast<Scalar>(view.priors(static_cast<std::uint32_t>(c), blob::prior::kClass));
      // A zero prior (allowed by the verifier) rules the class out: a huge negative log, not -inf.
      log_prior_[c] = prior_[c] > Scalar(0) ? detmath::log(prior_[c]) : Scalar(-1e30);
    }
    smoothing_ = config.class_smoothing_ticks > 0.0f;
    step_ = smoothing_ ? Scalar(1) - detmath::exp(Scalar(-1) /
                                                  static_cast<Scalar>(config.class_smoothing_ticks))
                       : Scalar(1);
  }

  void reset(const Shape& sh) {
    for (int c = 0; c < sh.classes(); ++c)
      prob_[c] = prior_[c];
  }

  // This frame's posterior, folded into the probabilities. `e` is the prior predictive's
  // evidence frame; `pp` has evaluated every class (unless the evidence is the LDA).
  void update(const Shape& sh, const Scalar* y, const Scalar* e,
              const LdaEvidence<Shape, Scalar>& lda, const PriorPredictive<Shape, Scalar>& pp,
              const ClassBlends<Shape, Scalar>& blends) {
    if (sh.classes() == 1) {
      prob_[0] = Scalar(1);
      return;
    }
    Scalar logit[kC];
    Scalar p[kC];
    Scalar sum = Scalar(0);
    if (evidence_ == ClassEvidence::kLda) {
      lda.logits(sh, y, logit);
      sum = shifted_exp(logit, sh.classes(), p);
    } else if (blends.levels() > 0) {
      sum = blends.posterior(sh, pp, e, p);
    } else {
      for (int c = 0; c < sh.classes(); ++c)
        logit[c] = log_prior_[c] + pp.loglik(c);
      sum = shifted_exp(logit, sh.classes(), p);
    }
    for (int c = 0; c < sh.classes(); ++c) {
      const Scalar now = p[c] / sum;
      prob_[c] = smoothing_ ? prob_[c] + step_ * (now - prob_[c]) : now;
    }
  }

  Scalar probability(int c) const { return prob_[c]; }
  const Scalar* priors() const { return prior_; }
  const Scalar* log_priors() const { return log_prior_; }

 private:
  ClassEvidence evidence_ = ClassEvidence::kPriorPredictive;
  Scalar prior_[kC] = {};
  Scalar log_prior_[kC] = {};
  Scalar prob_[kC] = {};
  bool smoothing_ = false;
  Scalar step_ = Scalar(1);
};

}  // namespace bbip::fw
