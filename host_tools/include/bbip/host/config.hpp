// Model configuration (YAML): which dataset columns are observed and controlled, and the robot.
// Later sections (basis, filter, training) are read by the trainer.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bbip/host/dataset.hpp"

namespace bbip::host {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RobotConfig {
  std::filesystem::path urdf;  // absolute (resolved against the config's folder); empty = none
  std::vector<std::pair<std::string, std::string>> chains;  // (root, tip)
};

// The safety model the trainer writes into the blob (section `safety`, optional; docs/safety.md).
// Without the section a model has no safety model and the gate passes its predictions through.
struct SafetyConfig {
  bool enabled = false;
  double margin_m = 0.02;                   // clearance every checked capsule pair keeps
  double time_to_full_speed_s = 0.25;       // acceleration limit = the URDF velocity limit / this
  int gjk_iterations = 64;                  // libccd's iteration bound per pair
  std::vector<std::string> keepout_centre;  // three observed DoFs (x, y, z); empty = none
  double keepout_radius_m = 0.02;  // the keep-out sphere around that centre (docs/safety.md)
};

// Trainer and filter settings (sections `basis`, `filter`, `training`; all optional). These are
// the defaults a config gets for a key it leaves out, and the values of the default config
// (host_tools/config/hug_default.yaml; Config.CodeDefaultsAreTheDefaultConfig).
struct TrainSettings {
  int basis_count = 9;                     // Gaussian basis functions per DoF
  double basis_width = 0.012;              // variance s of exp(-(x - c)^2 / (2 s)), phase units
  double ridge = 1e-6;                     // added to Phi^T Phi in the per-demo least squares
  double phase_prior_variance = 1e-4;      // phase at the start of an interaction ~ N(0, this)
  double process_noise = 1e-7;             // q of Q = q [[1/4, 1/2], [1/2, 1]] (dt = one tick)
  double tick_rate_hz = 120.0;             // the firmware's tick: phase velocities are per tick
  double measurement_noise_scale = 300.0;  // R = scale * mean squared basis-fit residual
  int ensemble_capacity = 0;               // max members per class; 0 = one per training demo
  std::uint64_t split_seed = 1;
  double validation_fraction = 0.2;
  double outlier_sigma = 4.0;  // paper: 4 standard deviations; 0 disables
};

// The units of the columns (`dataset.units`, optional): reports give errors in them.
struct Units {
  std::string observed;    // e.g. "m"; empty: not given
  std::string controlled;  // e.g. "rad"; empty: not given
};

struct Config {
  std::filesystem::path path;
  ColumnSpec columns;
  Units units;
  RobotConfig robot;
  SafetyConfig safety;
  TrainSettings train;
  // Section `single_class` (optional; `bbip tune` writes it): the basis and noise settings of the
  // single-class baseline (BIP, `bbip train --single-class`) where they differ from B-BIP's.
  std::optional<TrainSettings> single_class_train;
  // The optional keys the file left out, each as "section.key value" (the default it gets).
  std::vector<std::string> defaulted;

  // The settings a model trains with: the single-class ones for BIP when the file has them.
  const TrainSettings& settings(bool single_class) const {
    return single_class && single_class_train ? *single_class_train : train;
  }
};

// Throws ConfigError ("<file>: <what>") on unreadable YAML, unknown top-level keys, missing or
// empty column lists, duplicate names, a column named `t`, or a malformed robot section. A
// missing `dataset` section (or its keys at the top level) gets an error that shows the expected
// form. Prints one line naming the optional keys left out and the defaults they get.
Config load_config(const std::filesystem::path& path);

std::filesystem::path default_config_path();  // host_tools/config/hug_default.yaml

// Writes `config` as a config file that load_config reads back to the same values (the robot's
// URDF as an absolute path), with `comment` as its first lines.
void write_config(const Config& config, const std::filesystem::path& path,
                  const std::string& comment);

// Checks that every configured column exists in `table`; DataError (header line) otherwise.
void check_columns(const Config& config, const CsvTable& table);

}  // namespace bbip::host
