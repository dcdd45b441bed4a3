// What the filter is configured with and what one tick gives back (docs/runtime.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace bbip::fw {

// Where the class posterior of a frame comes from (docs/runtime.md, "One tick", step 4).
enum class ClassEvidence : std::uint8_t {
  // log pi_c + log N(y; m_c, C_c + N): m_c, C_c the mean and covariance over class c's members
  // of the observed DoFs of their *training demo* (the blob's prior weights) at the member's
  // *current* phase; N the model's evidence noise (ENOI; R for a format 1.0 blob).
  kPriorPredictive = 0,
  // The paper (Sec. III-C): softmax of the reduced-rank LDA of the frame.
  kLda = 1,
};

// Most blend levels per class pair (FilterConfig::class_blend_levels).
inline constexpr int kMaxClassBlendLevels = 7;
// Most frames in the slope of the look-ahead evidence (FilterConfig::evidence_slope_frames).
inline constexpr int kMaxSlopeFrames = 32;

struct FilterConfig {
  std::uint64_t seed = 1;              // process and measurement noise stream
  float phase_lookahead_ticks = 0.0f;  // predict the response this many ticks ahead
  ClassEvidence class_evidence = ClassEvidence::kPriorPredictive;
  // Time constant (ticks) of a first-order low-pass on the class probabilities (0 = the paper's
  // per-frame posterior); class_posterior.hpp.
  float class_smoothing_ticks = 5.0f;
  // Blends of two classes as hypotheses of the prior predictive evidence, per class pair
  // (0 = pure classes only; at most kMaxClassBlendLevels); class_blends.hpp.
  int class_blend_levels = 3;
  // The prior predictive evidence reads the frame this many ticks ahead, by the slope of the last
  // evidence_slope_frames frames (2..kMaxSlopeFrames), against the demos extrapolated alike
  // (0 = the frame itself); frame_lookahead.hpp.
  float evidence_lookahead_ticks = 24.0f;  // 0.2 s at 120 Hz
  int evidence_slope_frames = 6;
};

enum class TickStatus : std::uint8_t {
  kUpdated = 0,          // observation used
  kPredictOnly,          // no observation this tick
  kRejectedNonFinite,    // NaN/Inf in the observation: predict-only (input check)
  kRejectedImplausible,  // observation out of range: predict-only (input check)
  kStateFault,           // non-finite numbers in the filter: reset to the prior, reported
  kNotInitialised,
};

// The filter's outputs; the first controlled() and classes() entries are the model's.
template <typename Shape, typename Scalar>
struct FilterOutput {
  std::array<Scalar, static_cast<std::size_t>(Shape::kMaxControlled)> controlled{};
  std::array<Scalar, static_cast<std::size_t>(Shape::kMaxClasses)> class_probability{};
  Scalar phase = Scalar(0);
  Scalar phase_velocity = Scalar(0);  // per tick
  Scalar phase_spread = Scalar(0);    // probability-weighted standard deviation of the phase
};

}  // namespace bbip::fw
