// bbip replay: the firmware's controller tick driven from recorded demos with a simulated clock.
// One implementation, two drivers: this runs fw::Controller exactly as the board does, in a
// capacity shape (firmware/include/bbip/fw/shape.hpp) that takes a model of any dimensions up
// to replay_capacity() with no build at run time.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bbip/fw/controller.hpp"
#include "bbip/host/dataset.hpp"

namespace bbip::host {

struct ReplayRow {
  double t = 0;
  std::vector<double> controlled;  // the filter's prediction
  std::vector<double> command;     // what the safety gate let out of it (the joints' command)
  double phase = 0, phase_velocity = 0, phase_spread = 0;
  std::vector<double> class_probability;
  fw::TickStatus status = fw::TickStatus::kUpdated;
  fw::GateState gate = fw::GateState::kUngated;
  fw::PairReport pair{};  // when braking or held: the pair that stopped the arms
  int gjk_calls = 0;
  bool has_truth = false;  // the demo had a frame at this tick
};

// The gated commands of one replay checked against the safety model after the fact (the limits
// from the blob, the collision check by a second gate on each command with the tick's head).
struct CommandCheck {
  double worst_speed = 0;           // max over ticks and joints of |velocity| / its limit
  double worst_acceleration = 0;    // of |velocity change| / tick / its limit
  int outside_position_limits = 0;  // ticks with a joint outside its position limits
  int within_margin = 0;            // ticks whose command has a pair within its margin
  int changed = 0;                  // ticks where the command is not the prediction
  double deviation_sum = 0;         // over ticks, of the largest |command - prediction| of a joint

  // Over several replays: the worst of the peaks, the sums of the counts.
  void add(const CommandCheck& o);
};

struct ReplayResult {
  std::vector<ReplayRow> rows;
  double mse = -1;  // over ticks with a frame and all controlled DoFs; -1 without ground truth
  double command_mse = -1;   // the same for the gated command
  double tick_period_s = 0;  // rows[k].t = rows[0].t + k x this
  fw::TickCounters counters;
  fw::GateCounters gate;       // this demo's
  CommandCheck command_check;  // when gated
};

// The firmware controller loaded with one model.
class ReplayEngine {
 public:
  virtual ~ReplayEngine() = default;
  // "model 1a2b3c4d (3 classes, 520 members, 9+14 DoFs, 9 basis)"
  virtual std::string model_name() const = 0;
  virtual std::vector<std::string> observed_names() const = 0;
  virtual std::vector<std::string> controlled_names() const = 0;
  virtual std::vector<std::string> class_names() const = 0;
  // The rate the controller ticks at: the model's (the blob's TICK).
  virtual double tick_rate_hz() const = 0;
  // Whether the model has a safety model (else the gate passes predictions through, kUngated),
  // and the names of its capsules' pairs for reports ("" without one).
  virtual bool gated() const = 0;
  virtual std::string pair_name(const fw::PairReport& p) const = 0;
  // Replays one recorded demo from the prior. Ticks run at the model's rate from the first
  // frame's time; each tick takes the frame nearest it within half a period (a tick with none is
  // predict-only), so demos recorded at any rate, with jittered or missing timestamps, replay.
  virtual ReplayResult run(const CsvTable& demo) = 0;
  // The gate of every run after this starts at rest at these joint positions (Dc values, rad;
  // empty: at the first prediction), as the board's gate starts where its drives are.
  virtual void set_initial_joints(const std::vector<float>& q) = 0;
};

// Loads `blob` into the firmware controller. Throws with the verifier's status if it does not
// verify, and names the capacities if it is larger than they are.
std::unique_ptr<ReplayEngine> make_replay_engine(const std::vector<std::uint8_t>& blob,
                                                 const fw::ControllerConfig& config);
// The largest model the replay takes, e.g. "16 classes, 32+32 DoFs, 32 basis, 2048 members".
std::string replay_capacity();

// The demonstrated robot motion against a model's safety model: every frame of every demo through
// the gate's own check (its capsules placed at the demo's joint angles, the keep-out at the
// demo's head), as `bbip train` and `bbip eval` report it. A demonstration within a margin means
// the safety model would stop what the robot was shown to do.
struct PairAudit {
  int first = 0, second = 0;  // capsule indices (second == capsules: the keep-out)
  int frames = 0, demos = 0;  // frames and demos where this pair was the first within the margin
  double min_clearance_m = 0;
};
struct SafetyAudit {
  int demos = 0, frames = 0;
  int demos_within = 0, frames_within = 0;  // with some pair within its margin
  std::vector<PairAudit> pairs;             // most frames first
  int capsules = 0;
};
// Empty (demos 0) when the model has no safety model.
SafetyAudit audit_demonstrations(const std::vector<std::uint8_t>& blob,
                                 const std::vector<const Demo*>& demos);

void write_replay_csv(const std::string& path, const ReplayEngine& engine, const ReplayResult& r);

}  // namespace bbip::host
