// The controller tick (DESIGN.md section 9; docs/architecture.md): one stage each, in order,
//   1. input check (input_check.hpp): is this observation usable?
//   2. filter (blended_filter.hpp): predict, and with a usable observation update;
//   3. safety gate (safety_gate.hpp): joint position, velocity and acceleration limits and the
//      capsules' collision check turn the filter's prediction into the command;
//   4. output: the command, the gate's state and the tick's status and counters for the bus
//      (firmware/board/include/bbip/board/board_app.hpp sends them).
// The board application and the host's replay harness both run this, so a replay is the tick the
// robot runs.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bbip/blob/verify.hpp"
#include "bbip/fw/blended_filter.hpp"
#include "bbip/fw/filter_types.hpp"
#include "bbip/fw/input_check.hpp"
#include "bbip/fw/safety_gate.hpp"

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

  // The counts since `b` (an earlier copy of these counters).
  TickCounters since(const TickCounters& b) const {
    return {ticks - b.ticks,
            updates - b.updates,
            predict_only - b.predict_only,
            rejected_non_finite - b.rejected_non_finite,
            rejected_implausible - b.rejected_implausible,
            state_faults - b.state_faults};
  }
};

// One tick's outputs: the filter's prediction and the command the gate let out of it.
template <typename Shape, typename Scalar>
struct ControllerOutput {
  FilterOutput<Shape, Scalar> prediction{};
  GateOutput<Shape> gate{};  // gate.command is what goes to the joints
};

template <typename Shape, typename Scalar>
class Controller {
 public:
  using Filter = BlendedFilter<Shape, Scalar>;
  using Output = ControllerOutput<Shape, Scalar>;
  using Gate = SafetyGate<Shape>;

  blob::Status init(const std::uint8_t* data, std::size_t size, const ControllerConfig& config) {
    config_ = config;
    counters_ = TickCounters{};
    const blob::Status st = filter_.init(data, size, config.filter);
    if (st == blob::Status::kOk) {
      gate_.configure(filter_.model(), filter_.model().tick_rate_hz);
      input_.configure(config.input, filter_.shape().observed(),
                       1.0 / static_cast<double>(filter_.model().tick_rate_hz));
    }
    return st;
  }

  // Back to the prior (the counters keep counting); the gate starts at rest from `q_actual` (the
  // drives' positions; null: from the next prediction).
  void reset(const float* q_actual = nullptr) {
    filter_.reset();
    gate_.reset(q_actual);
    input_.reset();
  }

  // Whether tick() would take `observation` now (the input check alone; the state unchanged).
  bool usable(const Scalar* observation) const {
    return input_.check(observation) == TickStatus::kUpdated;
  }

  // One tick at the model's rate. `observation` (observed() values, the model's order) may be
  // null.
  TickStatus tick(const Scalar* observation, Output* out) {
    // 1. Input check.
    const TickStatus input = input_.check(observation);
    const Scalar* usable = input == TickStatus::kUpdated ? observation : nullptr;
    // 2. Filter: an observation that did not pass gives a predict-only tick.
    TickStatus status = filter_.tick(usable, &out->prediction);
    if (status == TickStatus::kNotInitialised) return status;
    if (status == TickStatus::kPredictOnly) status = input;
    input_.end_tick(observation, input, status == TickStatus::kUpdated);
    // 3. Safety gate: the command from the prediction (the keep-out from a usable observation).
    (void)gate_.step(out->prediction.controlled.data(), usable, &out->gate);
    // 4. Output: the status and counters go out with the command.
    count(status);
    return status;
  }

  // A hold (the board application's, when the person's motion is lost): the command brakes to
  // rest where the arms can stop, and stays there; the filter runs on predict-only.
  // begin_hold() fixes the rest point (Dc values into `rest`), tick_hold() steps to it.
  void begin_hold(float* rest) {
    gate_.rest_point(rest);
    gate_.forget_target();
  }
  TickStatus tick_hold(const float* rest, Output* out) {
    TickStatus status = filter_.tick(nullptr, &out->prediction);
    if (status == TickStatus::kNotInitialised) return status;
    input_.end_tick(nullptr, TickStatus::kPredictOnly, false);
    (void)gate_.step(rest, static_cast<const Scalar*>(nullptr), &out->gate);
    count(status);
    return status;
  }

  // The board's transmit queue refused joint j's command: the gate plans on from where that
  // drive holds (SafetyGate::drive_held).
  void drive_held(int j, float q) { gate_.drive_held(j, q); }

  const TickCounters& counters() const { return counters_; }
  const ControllerConfig& config() const { return config_; }
  const Filter& filter() const { return filter_; }
  const Gate& gate() const { return gate_; }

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
  Gate gate_;
  InputCheck<Scalar, Shape::kMaxObserved> input_;
  ControllerConfig config_{};
  TickCounters counters_{};
};

}  // namespace bbip::fw
