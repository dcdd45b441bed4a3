// The input stage of a tick: an observation the filter may use, or a reason it may not. A NaN or
// Inf (a lost marker) or a value beyond max_abs_observation (physically impossible: a marker
// swap, a unit error) is rejected before it reaches the filter, and that tick is predict-only.
#pragma once

#include "bbip/fw/filter_types.hpp"

namespace bbip::fw {

struct InputCheckConfig {
  float max_abs_observation = 10.0f;  // |y| beyond this (m) is rejected
};

// kUpdated: usable; kPredictOnly: none given; kRejectedNonFinite (wins over implausible) or
// kRejectedImplausible.
template <typename Scalar>
TickStatus check_observation(const Scalar* y, int n, const InputCheckConfig& config) {
  if (y == nullptr) return TickStatus::kPredictOnly;
  TickStatus status = TickStatus::kUpdated;
  const auto limit = static_cast<Scalar>(config.max_abs_observation);
  for (int i = 0; i < n; ++i) {
    const Scalar v = y[i];
    if (!(v == v) || v - v != Scalar(0)) {
      status = TickStatus::kRejectedNonFinite;
    } else if (status == TickStatus::kUpdated && (v > limit || v < -limit)) {
      status = TickStatus::kRejectedImplausible;
    }
  }
  return status;
}

}  // namespace bbip::fw
