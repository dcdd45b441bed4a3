// The paper's class evidence (Sec. III-C): the reduced-rank LDA of the frame, z = W^T (y - m),
// and per class the logit b0_c + b_c . z (FilterConfig::class_evidence = kLda).
#pragma once

#include <cstdint>

#include "bbip/blob/verify.hpp"

namespace bbip::fw {

template <typename Shape, typename Scalar>
class LdaEvidence {
  static constexpr int kK = Shape::kMaxLdaRank > 0 ? Shape::kMaxLdaRank : 1;

 public:
  void load(const Shape& sh, const blob::ModelView& view) {
    for (int i = 0; i < sh.observed(); ++i) {
      mean_[i] = static_cast<Scalar>(view.lda_mean[static_cast<std::uint32_t>(i)]);
      for (int k = 0; k < sh.lda_rank(); ++k) {
        w_[i][k] = static_cast<Scalar>(
            view.lda_projection(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(k)));
      }
    }
    for (int c = 0; c < sh.classes(); ++c) {
      for (int k = 0; k < sh.lda_rank(); ++k) {
        b_[c][k] = static_cast<Scalar>(
            view.lda_coef(static_cast<std::uint32_t>(c), static_cast<std::uint32_t>(k)));
      }
      b0_[c] = static_cast<Scalar>(view.lda_intercept[static_cast<std::uint32_t>(c)]);
    }
  }

  // logit[0..classes()) of frame y.
  void logits(const Shape& sh, const Scalar* y, Scalar* logit) const {
    Scalar z[kK] = {};
    for (int k = 0; k < sh.lda_rank(); ++k) {
      Scalar acc = Scalar(0);
      for (int i = 0; i < sh.observed(); ++i)
        acc += w_[i][k] * (y[i] - mean_[i]);
      z[k] = acc;
    }
    for (int c = 0; c < sh.classes(); ++c) {
      Scalar acc = b0_[c];
      for (int k = 0; k < sh.lda_rank(); ++k)
        acc += b_[c][k] * z[k];
      logit[c] = acc;
    }
  }

 private:
  Scalar mean_[Shape::kMaxObserved] = {};
  Scalar w_[Shape::kMaxObserved][kK] = {};
  Scalar b_[Shape::kMaxClasses][kK] = {};
  Scalar b0_[Shape::kMaxClasses] = {};
};

}  // namespace bbip::fw
