// bbip tune: the basis and noise settings of B-BIP and of BIP chosen by cross-validation over
// the training demos (docs/tuning.md, "bbip tune"). Each candidate is scored by the firmware's
// own controller (the replay harness) on the demos its fold held out.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "bbip/host/config.hpp"
#include "bbip/host/dataset.hpp"

namespace bbip::host {

struct TuneOptions {
  int folds = 5;                  // at most; fewer when there are fewer people or demos
  std::uint64_t seed = 1;         // the demo folds' shuffle and the filter's noise seed
  double min_improvement = 0.01;  // a candidate must lower the CV MSE by this share to be taken
  bool bip = true;                // also tune the single-class baseline
  std::function<void(const std::string&)> progress;  // one line per candidate; may be empty
};

// One candidate the search scored.
struct TuneTrial {
  std::string method;     // B-BIP or BIP
  std::string parameter;  // basis.count, basis.width, filter.measurement_noise_scale, ...
  double value = 0;
  double cv_mse = 0;  // mean over the held-out demos of the controlled DoFs' MSE
  bool taken = false;
  double seconds = 0;
};

struct TuneResult {
  std::string folds;      // how the folds were made, e.g. "5 folds by person (15 people)"
  std::size_t demos = 0;  // after outliers
  TrainSettings bbip, bip;
  double bbip_cv_mse = 0, bip_cv_mse = 0;  // of the chosen settings
  std::vector<TuneTrial> trials;
};

// The person a demo's file name names: the part of its stem before the first '_' ("p03" for
// p03_d07.csv), or "" when there is none.
std::string person_of(const Demo& demo);

// Drops the config's outliers once, makes the folds (by person when every file name says who and
// there are at least two people, else by demo, dealt per class after a seeded shuffle), then per
// method one pass of coordinate descent from the config's values over, in turn,
//   basis.count  c + {-4, -2, 0, +2, +4} (3..32)      basis.width  w x {1/4, 1/2, 1, 2, 4}
//   filter.measurement_noise_scale  s x {1/10, 1/3, 1, 3, 10}
//   filter.process_noise            q x {1/10, 1/3, 1, 3, 10}
// keeping a candidate only if it lowers the CV MSE by more than options.min_improvement.
TuneResult tune(const Dataset& data, const Config& config, const TuneOptions& options);

// The config with the tuned settings (B-BIP's in basis/filter, BIP's in single_class).
Config tuned_config(const Config& config, const TuneResult& result);

// The table of what was tried, as Markdown.
std::string tune_table(const TuneResult& result);

// bbip tune and bbip eval --tune: tune() with a progress line per candidate on stdout, then the
// table and the chosen settings printed, and the tuned config written to `out` (the table beside
// it as <out>.md). `source` names the demos in the file's comment.
TuneResult tune_and_write(const Dataset& data, const Config& config, TuneOptions options,
                          const std::filesystem::path& out, const std::string& source);

}  // namespace bbip::host
