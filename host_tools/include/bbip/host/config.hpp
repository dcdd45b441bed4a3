// Model configuration (YAML): which dataset columns are observed and controlled, and the robot.
// Later sections (basis, filter, training) are read by the trainer.
#pragma once

#include <filesystem>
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

struct Config {
  std::filesystem::path path;
  ColumnSpec columns;
  RobotConfig robot;
};

// Throws ConfigError ("<file>: <what>") on unreadable YAML, unknown top-level keys, missing or
// empty column lists, duplicate names, a column named `t`, or a malformed robot section.
Config load_config(const std::filesystem::path& path);

std::filesystem::path default_config_path();  // host_tools/config/hug_default.yaml

// Checks that every configured column exists in `table`; DataError (header line) otherwise.
void check_columns(const Config& config, const CsvTable& table);

}  // namespace bbip::host
