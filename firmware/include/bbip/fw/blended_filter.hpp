// The Blending Bayesian Interaction Primitives filter (paper Section III; docs/runtime.md has the
// tick step by step, docs/architecture.md the parts).
//
// BlendedFilter<Shape, Scalar> coordinates the parts, one file each in this folder: the ensemble
// and its predict step, the EnKF update, the class evidence (LDA, prior predictive, blends, frame
// look-ahead) and posterior, the output blend. Shape is ExactShape<Dims> (the flash image) or a
// CapacityShape (the host's replay of any model); Scalar is float on the firmware, double on the
// host for the precision check. All storage lives inside the object: no heap, no exceptions, no
// data-dependent loop counts. The observation reaching tick() has passed the input check
// (controller.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "bbip/blob/verify.hpp"
#include "bbip/fw/basis.hpp"
#include "bbip/fw/class_blends.hpp"
#include "bbip/fw/class_posterior.hpp"
#include "bbip/fw/enkf_update.hpp"
#include "bbip/fw/ensemble.hpp"
#include "bbip/fw/filter_types.hpp"
#include "bbip/fw/frame_lookahead.hpp"
#include "bbip/fw/lda_evidence.hpp"
#include "bbip/fw/output_blend.hpp"
#include "bbip/fw/prior_predictive.hpp"
#include "bbip/fw/rng.hpp"
#include "bbip/fw/shape.hpp"

namespace bbip::fw {

template <typename Shape, typename Scalar>
class BlendedFilter {
 public:
  using Output = FilterOutput<Shape, Scalar>;

  // Verifies the blob against the shape and loads it. The blob must stay valid (in flash) for
  // the filter's lifetime: reset() re-reads the prior ensemble from it.
  blob::Status init(const std::uint8_t* data, std::size_t size, const FilterConfig& config) {
    initialised_ = false;
    const blob::Status st =
        shape_.verify(data, size, verify_ws_, sizeof verify_ws_ / sizeof(float), &view_, &diag_);
    if (st != blob::Status::kOk) return st;
    config_ = config;
    prior_evidence_ =
        shape_.classes() > 1 && config.class_evidence == ClassEvidence::kPriorPredictive;
    basis_.load(shape_, view_);
    ensemble_.load(shape_, view_);
    enkf_.load(shape_, view_);
    lda_.load(shape_, view_);
    prior_predictive_.load(shape_, view_);
    posterior_.load(shape_, view_, config);
    blends_.configure(shape_, config, prior_evidence_, posterior_.priors(),
                      posterior_.log_priors());
    lookahead_.configure(config, prior_evidence_);
    reset();
    initialised_ = true;
    return blob::Status::kOk;
  }

  // Back to the prior: the ensemble from the blob, class probabilities = priors, RNG reseeded.
  void reset() {
    ensemble_.reset(shape_, view_);
    posterior_.reset(shape_);
    rng_.reseed(config_.seed);
    lookahead_.restart();
  }

  // One tick: predict; with an observation (observed() values in the model's order, checked by
  // the input stage) the class posterior and the update; then the outputs. Null: predict-only.
  TickStatus tick(const Scalar* observation, Output* out) {
    if (!initialised_) return TickStatus::kNotInitialised;
    TickStatus status = TickStatus::kPredictOnly;
    ensemble_.predict(shape_, rng_);
    if (observation != nullptr) {
      status = update(observation) ? TickStatus::kUpdated : fault();
    } else {
      lookahead_.gap();
    }
    const float ahead = config_.phase_lookahead_ticks;
    if (!output_.compute(shape_, ensemble_, basis_, posterior_, ahead, out)) {
      status = fault();
      output_.compute(shape_, ensemble_, basis_, posterior_, ahead, out);  // the prior's: finite
    }
    return status;
  }

  const Shape& shape() const { return shape_; }
  const blob::ModelView& model() const { return view_; }
  const blob::Diagnostic& diagnostic() const { return diag_; }
  const Scalar* member(int j) const { return ensemble_.member(j); }  // one member's state (tests)

 private:
  bool update(const Scalar* y) {
    lookahead_.remember(shape_, y);
    if (!enkf_.predict_observations(shape_, ensemble_, basis_)) return false;
    if (prior_evidence_) {
      for (int c = 0; c < shape_.classes(); ++c) {
        if (!prior_predictive_.evaluate(shape_, c, view_, ensemble_, basis_, enkf_.member_basis(),
                                        enkf_.kPhiStride, lookahead_, y)) {
          return false;
        }
      }
    }
    posterior_.update(shape_, y, lookahead_.frame(y), lda_, prior_predictive_, blends_);
    for (int c = 0; c < shape_.classes(); ++c) {
      if (!enkf_.update(shape_, c, y, posterior_.probability(c), rng_, ensemble_)) return false;
    }
    return true;
  }

  TickStatus fault() {
    reset();
    return TickStatus::kStateFault;
  }

  Shape shape_{};
  Basis<Shape, Scalar> basis_;
  Ensemble<Shape, Scalar> ensemble_;
  EnkfUpdate<Shape, Scalar> enkf_;
  LdaEvidence<Shape, Scalar> lda_;
  PriorPredictive<Shape, Scalar> prior_predictive_;
  ClassBlends<Shape, Scalar> blends_;
  FrameLookahead<Shape, Scalar> lookahead_;
  ClassPosterior<Shape, Scalar> posterior_;
  OutputBlend<Shape, Scalar> output_;
  Rng rng_{};
  FilterConfig config_{};
  bool prior_evidence_ = false;  // the class evidence is the prior predictive (C > 1)
  bool initialised_ = false;
  float verify_ws_[Shape::kMaxObserved * Shape::kMaxObserved] = {};
  blob::ModelView view_{};
  blob::Diagnostic diag_{};
};

}  // namespace bbip::fw
