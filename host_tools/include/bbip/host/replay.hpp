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
  std::vector<double> controlled;
  double phase = 0, phase_velocity = 0, phase_spread = 0;
  std::vector<double> class_probability;
  fw::TickStatus status = fw::TickStatus::kUpdated;
  bool has_truth = false;  // the demo had a frame at this tick
};

struct ReplayResult {
  std::vector<ReplayRow> rows;
  double mse = -1;  // over ticks with a frame and all controlled DoFs; -1 without ground truth
  double tick_period_s = 0;  // rows[k].t = rows[0].t + k x this
  fw::TickCounters counters;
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
  // Replays one recorded demo from the prior. Ticks run at the model's rate from the first
  // frame's time; each tick takes the frame nearest it within half a period (a tick with none is
  // predict-only), so demos recorded at any rate, with jittered or missing timestamps, replay.
  virtual ReplayResult run(const CsvTable& demo) = 0;
};

// Loads `blob` into the firmware controller. Throws with the verifier's status if it does not
// verify, and names the capacities if it is larger than they are.
std::unique_ptr<ReplayEngine> make_replay_engine(const std::vector<std::uint8_t>& blob,
                                                 const fw::ControllerConfig& config);
// The largest model the replay takes, e.g. "16 classes, 32+32 DoFs, 32 basis, 2048 members".
std::string replay_capacity();

void write_replay_csv(const std::string& path, const ReplayEngine& engine, const ReplayResult& r);

}  // namespace bbip::host
