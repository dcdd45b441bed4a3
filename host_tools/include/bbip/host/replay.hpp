// bbip replay: the firmware's filter driven from recorded demos with a simulated 120 Hz clock.
// One implementation, two drivers: this runs BlendedFilter<Dims, float> exactly as the board does.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bbip/blended_filter.hpp"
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
  fw::FilterCounters counters;
};

// The firmware filter for one compiled-in model, behind a type-erased interface.
class ReplayEngine {
 public:
  virtual ~ReplayEngine() = default;
  virtual const char* model_name() const = 0;
  virtual std::vector<std::string> observed_names() const = 0;
  virtual std::vector<std::string> controlled_names() const = 0;
  virtual std::vector<std::string> class_names() const = 0;
  // Replays one recorded demo from the prior. Ticks run every 1/rate_hz from the first frame's
  // time; a tick with no frame within half a period is a predict-only tick.
  virtual ReplayResult run(const CsvTable& demo, double rate_hz = 120.0) = 0;
};

// Loads `blob` into the firmware build whose compile-time dimensions match it (the models
// compiled into this binary with bbip_add_model). Throws with the verifier's status if none fits.
std::unique_ptr<ReplayEngine> make_replay_engine(const std::vector<std::uint8_t>& blob,
                                                 const fw::FilterConfig& config);
std::vector<std::string> compiled_models();
// Whether make_replay_engine() would find a firmware build for this blob (none is made).
bool has_replay_engine(const std::vector<std::uint8_t>& blob);
// The same lookup as make_replay_engine(), but null when no build fits (the blob must verify).
std::unique_ptr<ReplayEngine> find_replay_engine(const std::vector<std::uint8_t>& blob,
                                                 const fw::FilterConfig& config);
// Reads a file written by write_replay_csv back (controlled, phase, class probabilities, status).
ReplayResult read_replay_csv(const std::string& path, int controlled, int classes);  // "name (C classes, E members, Do+Dc DoFs)"

void write_replay_csv(const std::string& path, const ReplayEngine& engine, const ReplayResult& r);

}  // namespace bbip::host
