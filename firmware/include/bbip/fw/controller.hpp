// The controller tick (DESIGN.md section 9; docs/architecture.md): one stage each, in order,
//   1. input check (input_check.hpp): is this observation usable?
//   2. filter (blended_filter.hpp): predict, and with a usable observation update;
//   3. safety gate: joint limits and the arm capsules' collision check (issue 21: the stage
//      joins here, between the filter's command and its output);
//   4. output: the command and the tick's status and counters for the bus (the HAL, issue 22).
// The board application and the host's replay harness both run this, so a replay is the tick the
// robot runs.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bbip/blob/verify.hpp"
#include "bbip/fw/blended_filter.hpp"
#include "bbip/fw/filter_types.hpp"
#include "bbip/fw/input_check.hpp"

namespace bbip::fw {

struct ControllerConfig {
  FilterConfig filter{};
  InputCheckConfig input{};
};

// Ticks by outcome since init().
struct TickCounters {
  std::uint32_t ticks = 0;
  std::uint32_t updates = 0;
  std::uint32_t predict_only = 0;  // no observation given
  std::uint32_t rejected_non_finite = 0;
  std::uint32_t rejected_implausible = 0;
  std::uint32_t state_faults = 0;
};

template <typename Shape, typename Scalar>
class Controller {
 public:
  using Filter = BlendedFilter<Shape, Scalar>;
  using Output = typename Filter::Output;

  blob::Status init(const std::uint8_t* data, std::size_t size, const ControllerConfig& config) {
    config_ = config;
    counters_ = TickCounters{};
    return filter_.init(data, size, config.filter);
  }

  // Back to the prior (the counters keep counting).
  void reset() { filter_.reset(); }

  // One 120 Hz tick. `observation` (observed() values, the model's order) may be null.
  TickStatus tick(const Scalar* observation, Output* out) {
    // 1. Input check.
    const TickStatus input =
        check_observation(observation, filter_.shape().observed(), config_.input);
    // 2. Filter: an observation that did not pass gives a predict-only tick.
    TickStatus status = filter_.tick(input == TickStatus::kUpdated ? observation : nullptr, out);
    if (status == TickStatus::kNotInitialised) return status;
    if (status == TickStatus::kPredictOnly) status = input;
    // 3. Safety gate: issue 21.
    // 4. Output: the status and counters go out with the command.
    count(status);
    return status;
  }

  const TickCounters& counters() const { return counters_; }
  const Filter& filter() const { return filter_; }

 private:
  void count(TickStatus s) {
    ++counters_.ticks;
    counters_.updates += s == TickStatus::kUpdated ? 1u : 0u;
    counters_.predict_only += s == TickStatus::kPredictOnly ? 1u : 0u;
    counters_.rejected_non_finite += s == TickStatus::kRejectedNonFinite ? 1u : 0u;
    counters_.rejected_implausible += s == TickStatus::kRejectedImplausible ? 1u : 0u;
    counters_.state_faults += s == TickStatus::kStateFault ? 1u : 0u;
  }

  Filter filter_;
  ControllerConfig config_{};
  TickCounters counters_{};
};

}  // namespace bbip::fw
