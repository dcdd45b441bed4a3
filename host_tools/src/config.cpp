#include "bbip/host/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "bbip/blob/file_output.hpp"
#include "bbip/blob/format.hpp"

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

const char* const kExpectedDataset =
    "expected a section of this form:\n"
    "  dataset:\n"
    "    observed: [head_x, head_y, ...]    # the person's columns (the filter's input)\n"
    "    controlled: [joint_a, joint_b, ...] # the robot's columns (its response)\n"
    "    units: {observed: m, controlled: rad}  # optional, for the reports";

std::string number_text(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// The shortest text that reads back as exactly v.
std::string exact_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

namespace {

Config read_config(const std::filesystem::path& path) {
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
  static const std::set<std::string> known = {"dataset",  "robot",        "basis", "filter",
                                              "training", "single_class", "safety"};
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (key == "observed" || key == "controlled" || key == "units") {
      throw ConfigError(file + ": '" + key + "' belongs in the 'dataset' section; " +
                        kExpectedDataset);
    }
    if (!known.count(key)) throw ConfigError(file + ": unknown top-level key '" + key + "'");
  }
  Config cfg;
  cfg.path = path;
  const YAML::Node ds = root["dataset"];
  if (!ds || !ds.IsMap()) throw ConfigError(file + ": no 'dataset' section; " + kExpectedDataset);
  for (const auto& kv : ds) {
    const auto key = kv.first.as<std::string>();
    if (key != "observed" && key != "controlled" && key != "units") {
      throw ConfigError(file + ": unknown key 'dataset." + key + "'; " + kExpectedDataset);
    }
  }
  if (const YAML::Node u = ds["units"]) {
    if (!u.IsMap()) throw ConfigError(file + ": 'dataset.units' must be a mapping");
    for (const auto& kv : u) {
      const auto key = kv.first.as<std::string>();
      if (key != "observed" && key != "controlled") {
        throw ConfigError(file + ": unknown key 'dataset.units." + key + "'");
      }
      (key == "observed" ? cfg.units.observed : cfg.units.controlled) = kv.second.as<std::string>();
    }
  }
  cfg.columns.observed = string_list(ds["observed"], file, "dataset.observed");
  cfg.columns.controlled = string_list(ds["controlled"], file, "dataset.controlled");
  std::set<std::string> seen;
  for (const auto* list : {&cfg.columns.observed, &cfg.columns.controlled}) {
    for (const auto& n : *list) {
      if (n == "t") throw ConfigError(file + ": column 't' is time, not a degree of freedom");
      if (!seen.insert(n).second) throw ConfigError(file + ": column '" + n + "' named twice");
    }
  }
  // Optional settings: every key must be known, every value of the right type and range.
  auto section = [&](const char* name, const std::set<std::string>& keys) {
    const YAML::Node n = root[name];
    if (!n) return YAML::Node();
    if (!n.IsMap()) throw ConfigError(file + ": '" + name + "' must be a mapping");
    for (const auto& kv : n) {
      const auto key = kv.first.as<std::string>();
      if (!keys.count(key)) {
        throw ConfigError(file + ": unknown key '" + std::string(name) + "." + key + "'");
      }
    }
    return n;
  };
  auto number = [&](const YAML::Node& n, const char* sec_name, const char* key, double& into,
                    double lo, double hi) {
    if (!n || !n[key]) {
      cfg.defaulted.push_back(std::string(sec_name) + "." + key + " " + number_text(into));
      return;
    }
    try {
      into = n[key].as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(file + ": '" + sec_name + "." + key + "' must be a number");
    }
    if (!(into >= lo && into <= hi)) {
      throw ConfigError(file + ": '" + sec_name + "." + key + "' out of range [" +
                        std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
  };
  auto basis_count = [&](const YAML::Node& n, const char* sec_name, const char* key, int& into) {
    double v = into;
    number(n, sec_name, key, v, 1, 64);
    into = static_cast<int>(v);
    if (v != static_cast<double>(into)) {
      throw ConfigError(file + ": '" + sec_name + "." + key + "' must be an integer");
    }
  };
  TrainSettings& ts = cfg.train;
  double tmp = 0;
  const YAML::Node basis = section("basis", {"count", "width", "ridge"});
  basis_count(basis, "basis", "count", ts.basis_count);
  number(basis, "basis", "width", ts.basis_width, 1e-6, 10.0);
  number(basis, "basis", "ridge", ts.ridge, 0.0, 1e3);
  const YAML::Node filter = section("filter", {"phase_prior_variance", "process_noise",
                                               "measurement_noise_scale", "tick_rate_hz"});
  number(filter, "filter", "phase_prior_variance", ts.phase_prior_variance, 0.0, 1.0);
  number(filter, "filter", "process_noise", ts.process_noise, 0.0, 1.0);
  number(filter, "filter", "measurement_noise_scale", ts.measurement_noise_scale, 1e-6, 1e6);
  number(filter, "filter", "tick_rate_hz", ts.tick_rate_hz, 1.0,
         static_cast<double>(blob::kMaxTickRateHz));
  const YAML::Node training = section(
      "training", {"ensemble_capacity", "split_seed", "validation_fraction", "outlier_sigma"});
  tmp = ts.ensemble_capacity;
  number(training, "training", "ensemble_capacity", tmp, 0, 100000);
  ts.ensemble_capacity = static_cast<int>(tmp);
  tmp = static_cast<double>(ts.split_seed);
  number(training, "training", "split_seed", tmp, 0, 9007199254740992.0);
  ts.split_seed = static_cast<std::uint64_t>(tmp);
  number(training, "training", "validation_fraction", ts.validation_fraction, 0.0, 0.9);
  number(training, "training", "outlier_sigma", ts.outlier_sigma, 0.0, 1e3);

  if (root["single_class"]) {
    const YAML::Node sc = section(
        "single_class", {"basis_count", "basis_width", "measurement_noise_scale", "process_noise"});
    TrainSettings bip = ts;
    std::vector<std::string> ignored;
    std::swap(ignored, cfg.defaulted);  // a key left out here is B-BIP's value, not a default
    basis_count(sc, "single_class", "basis_count", bip.basis_count);
    number(sc, "single_class", "basis_width", bip.basis_width, 1e-6, 10.0);
    number(sc, "single_class", "measurement_noise_scale", bip.measurement_noise_scale, 1e-6, 1e6);
    number(sc, "single_class", "process_noise", bip.process_noise, 0.0, 1.0);
    std::swap(ignored, cfg.defaulted);
    cfg.single_class_train = bip;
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
  if (root["safety"]) {
    const YAML::Node sf =
        section("safety", {"margin_m", "time_to_full_speed_s", "gjk_iterations", "keepout"});
    SafetyConfig& sc = cfg.safety;
    sc.enabled = true;
    number(sf, "safety", "margin_m", sc.margin_m, 0.0, 0.5);
    number(sf, "safety", "time_to_full_speed_s", sc.time_to_full_speed_s, 1e-3, 10.0);
    double iters = sc.gjk_iterations;
    number(sf, "safety", "gjk_iterations", iters, 1,
           static_cast<double>(blob::safety::kMaxGjkIterations));
    sc.gjk_iterations = static_cast<int>(iters);
    if (iters != static_cast<double>(sc.gjk_iterations)) {
      throw ConfigError(file + ": 'safety.gjk_iterations' must be an integer");
    }
    if (const YAML::Node k = sf["keepout"]) {
      if (!k.IsMap() || !k["centre"]) {
        throw ConfigError(file +
                          ": 'safety.keepout' needs 'centre' (three observed columns) and "
                          "optionally 'radius_m'");
      }
      for (const auto& kv : k) {
        const auto key = kv.first.as<std::string>();
        if (key != "centre" && key != "radius_m") {
          throw ConfigError(file + ": unknown key 'safety.keepout." + key + "'");
        }
      }
      sc.keepout_centre = string_list(k["centre"], file, "safety.keepout.centre");
      if (sc.keepout_centre.size() != 3 || sc.keepout_centre[0] == sc.keepout_centre[1] ||
          sc.keepout_centre[1] == sc.keepout_centre[2] ||
          sc.keepout_centre[0] == sc.keepout_centre[2]) {
        throw ConfigError(file +
                          ": 'safety.keepout.centre' must name three different observed "
                          "columns (x, y, z)");
      }
      for (const auto& n : sc.keepout_centre) {
        if (std::find(cfg.columns.observed.begin(), cfg.columns.observed.end(), n) ==
            cfg.columns.observed.end()) {
          throw ConfigError(file + ": 'safety.keepout.centre' names '" + n +
                            "', which is not an observed column");
        }
      }
      number(k, "safety.keepout", "radius_m", sc.keepout_radius_m, 0.0, 5.0);
    }
  }
  if (!cfg.defaulted.empty()) {
    std::string list;
    for (const auto& d : cfg.defaulted)
      list += (list.empty() ? "" : ", ") + d;
    std::printf("config %s: not set, so the defaults: %s\n", path.filename().string().c_str(),
                list.c_str());
  }
  return cfg;
}

}  // namespace

Config load_config(const std::filesystem::path& path) {
  // yaml-cpp throws its own exceptions past the parse too: a key or an entry that is a list or a
  // mapping where a name belongs (found by fuzz.config_yaml). Each is the file's error.
  try {
    return read_config(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path.string() + ": " + e.what());
  }
}

std::filesystem::path default_config_path() {
  return std::filesystem::path(BBIP_SOURCE_DIR) / "host_tools/config/hug_default.yaml";
}

void write_config(const Config& c, const std::filesystem::path& path, const std::string& comment) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "dataset" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "observed" << YAML::Value << YAML::Flow << c.columns.observed;
  e << YAML::Key << "controlled" << YAML::Value << YAML::Flow << c.columns.controlled;
  if (!c.units.observed.empty() || !c.units.controlled.empty()) {
    e << YAML::Key << "units" << YAML::Value << YAML::Flow << YAML::BeginMap;
    if (!c.units.observed.empty()) e << YAML::Key << "observed" << YAML::Value << c.units.observed;
    if (!c.units.controlled.empty())
      e << YAML::Key << "controlled" << YAML::Value << c.units.controlled;
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  if (!c.robot.urdf.empty()) {
    e << YAML::Key << "robot" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "urdf" << YAML::Value << std::filesystem::absolute(c.robot.urdf).string();
    e << YAML::Key << "chains" << YAML::Value << YAML::BeginSeq;
    for (const auto& [root, tip] : c.robot.chains) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "root" << YAML::Value << root << YAML::Key
        << "tip" << YAML::Value << tip << YAML::EndMap;
    }
    e << YAML::EndSeq << YAML::EndMap;
  }
  const TrainSettings& t = c.train;
  e << YAML::Key << "basis" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "count" << YAML::Value << t.basis_count;
  e << YAML::Key << "width" << YAML::Value << exact_text(t.basis_width);
  e << YAML::Key << "ridge" << YAML::Value << exact_text(t.ridge) << YAML::EndMap;
  e << YAML::Key << "filter" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "phase_prior_variance" << YAML::Value << exact_text(t.phase_prior_variance);
  e << YAML::Key << "process_noise" << YAML::Value << exact_text(t.process_noise);
  e << YAML::Key << "measurement_noise_scale" << YAML::Value
    << exact_text(t.measurement_noise_scale);
  e << YAML::Key << "tick_rate_hz" << YAML::Value << exact_text(t.tick_rate_hz) << YAML::EndMap;
  e << YAML::Key << "training" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "ensemble_capacity" << YAML::Value << t.ensemble_capacity;
  e << YAML::Key << "split_seed" << YAML::Value << t.split_seed;
  e << YAML::Key << "validation_fraction" << YAML::Value << exact_text(t.validation_fraction);
  e << YAML::Key << "outlier_sigma" << YAML::Value << exact_text(t.outlier_sigma) << YAML::EndMap;
  if (c.safety.enabled) {
    const SafetyConfig& sc = c.safety;
    e << YAML::Key << "safety" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "margin_m" << YAML::Value << exact_text(sc.margin_m);
    e << YAML::Key << "time_to_full_speed_s" << YAML::Value << exact_text(sc.time_to_full_speed_s);
    e << YAML::Key << "gjk_iterations" << YAML::Value << sc.gjk_iterations;
    if (!sc.keepout_centre.empty()) {
      e << YAML::Key << "keepout" << YAML::Value << YAML::BeginMap;
      e << YAML::Key << "centre" << YAML::Value << YAML::Flow << sc.keepout_centre;
      e << YAML::Key << "radius_m" << YAML::Value << exact_text(sc.keepout_radius_m);
      e << YAML::EndMap;
    }
    e << YAML::EndMap;
  }
  if (c.single_class_train) {
    const TrainSettings& b = *c.single_class_train;
    e << YAML::Key << "single_class" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "basis_count" << YAML::Value << b.basis_count;
    e << YAML::Key << "basis_width" << YAML::Value << exact_text(b.basis_width);
    e << YAML::Key << "measurement_noise_scale" << YAML::Value
      << exact_text(b.measurement_noise_scale);
    e << YAML::Key << "process_noise" << YAML::Value << exact_text(b.process_noise) << YAML::EndMap;
  }
  e << YAML::EndMap;
  std::ostringstream f;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);)
    f << "# " << line << "\n";
  f << e.c_str() << "\n";
  blob::write_file_atomically(path, f.str());
}

void check_columns(const Config& config, const CsvTable& table) {
  (void)select_columns(table, config.columns, "");
}

}  // namespace bbip::host
