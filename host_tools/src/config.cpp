#include "bbip/host/config.hpp"

#include <yaml-cpp/yaml.h>

#include <set>

namespace bbip::host {
namespace {

std::vector<std::string> string_list(const YAML::Node& node, const std::string& file,
                                     const std::string& key) {
  if (!node || !node.IsSequence() || node.size() == 0) {
    throw ConfigError(file + ": '" + key + "' must be a non-empty list of column names");
  }
  std::vector<std::string> out;
  for (const auto& item : node) {
    if (!item.IsScalar()) throw ConfigError(file + ": '" + key + "' holds a non-name entry");
    out.push_back(item.as<std::string>());
  }
  return out;
}

}  // namespace

Config load_config(const std::filesystem::path& path) {
  const std::string file = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw ConfigError(file + ": cannot open");
  } catch (const YAML::Exception& e) {
    throw ConfigError(file + ": " + e.what());
  }
  if (!root.IsMap()) throw ConfigError(file + ": expected a mapping at the top level");
  static const std::set<std::string> known = {"dataset", "robot", "basis", "filter", "training"};
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (!known.count(key)) throw ConfigError(file + ": unknown top-level key '" + key + "'");
  }
  Config cfg;
  cfg.path = path;
  const YAML::Node ds = root["dataset"];
  if (!ds || !ds.IsMap()) throw ConfigError(file + ": missing 'dataset' section");
  cfg.columns.observed = string_list(ds["observed"], file, "dataset.observed");
  cfg.columns.controlled = string_list(ds["controlled"], file, "dataset.controlled");
  std::set<std::string> seen;
  for (const auto* list : {&cfg.columns.observed, &cfg.columns.controlled}) {
    for (const auto& n : *list) {
      if (n == "t") throw ConfigError(file + ": column 't' is time, not a degree of freedom");
      if (!seen.insert(n).second) throw ConfigError(file + ": column '" + n + "' named twice");
    }
  }
  if (const YAML::Node robot = root["robot"]) {
    if (!robot.IsMap() || !robot["urdf"] || !robot["chains"] || !robot["chains"].IsSequence()) {
      throw ConfigError(file + ": 'robot' needs 'urdf' and a list of 'chains'");
    }
    std::filesystem::path urdf = robot["urdf"].as<std::string>();
    if (urdf.is_relative()) urdf = path.parent_path() / urdf;
    cfg.robot.urdf = urdf.lexically_normal();
    for (const auto& ch : robot["chains"]) {
      if (!ch.IsMap() || !ch["root"] || !ch["tip"]) {
        throw ConfigError(file + ": every robot chain needs 'root' and 'tip'");
      }
      cfg.robot.chains.emplace_back(ch["root"].as<std::string>(), ch["tip"].as<std::string>());
    }
  }
  return cfg;
}

std::filesystem::path default_config_path() {
  return std::filesystem::path(BBIP_SOURCE_DIR) / "host_tools/config/hug_default.yaml";
}

void check_columns(const Config& config, const CsvTable& table) {
  (void)select_columns(table, config.columns, "");
}

}  // namespace bbip::host
