// bbip: the host command. Subcommands:
//   synth   write the simulated hug dataset
//   data    read a dataset through the reader (validates every file) and print its summary
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>

#include "bbip/host/config.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/synth.hpp"
#include "bbip/host/urdf_model.hpp"

namespace {

using namespace bbip::host;

RobotDescription robot_from(const Config& cfg) {
  if (cfg.robot.urdf.empty()) return load_default_robot();
  return load_robot(cfg.robot.urdf, cfg.robot.chains);
}

int run_synth(const SynthOptions& opt, const std::string& config_path) {
  const Config cfg =
      load_config(config_path.empty() ? default_config_path() : std::filesystem::path(config_path));
  const RobotDescription robot = robot_from(cfg);
  std::printf(
      "bbip synth: writing %d classes x %d people x %d demos + 2 x %d switching demos to %s\n", 3,
      opt.participants, opt.demos_per_class, opt.switching_demos, opt.out.c_str());
  const SynthResult r = synthesize(opt, robot);
  std::map<std::string, int> per_label;
  double dmin = 1e9, dmax = 0, clear = 1e9, speed = 0;
  long frames = 0;
  int glitches = 0;
  for (const auto& d : r.demos) {
    ++per_label[d.label];
    dmin = std::min(dmin, d.duration_s);
    dmax = std::max(dmax, d.duration_s);
    clear = std::min(clear, d.min_arm_clearance_m);
    speed = std::max(speed, d.max_speed_ratio);
    frames += std::lround(d.duration_s * opt.rate_hz) + 1;
    if (!d.glitch.empty()) ++glitches;
  }
  for (const auto& [label, n] : per_label)
    std::printf("  %-28s %4d demos\n", label.c_str(), n);
  std::printf("  %zu demos, %ld frames at %.0f Hz, durations %.2f-%.2f s\n", r.demos.size(), frames,
              opt.rate_hz, dmin, dmax);
  std::printf("  marker glitches injected: %d (listed in synth_truth.csv)\n", glitches);
  std::printf("  min arm-arm capsule clearance %.3f m; peak joint speed %.0f%% of the URDF limit\n",
              clear, 100.0 * speed);
  std::printf("  done in %.2f s\n", r.seconds);
  return 0;
}

int run_data(const std::string& dir, const std::string& config_path) {
  const Config cfg =
      load_config(config_path.empty() ? default_config_path() : std::filesystem::path(config_path));
  const Dataset ds = read_dataset(dir, cfg.columns);
  std::printf("dataset %s: %zu observed, %zu controlled DoFs\n", dir.c_str(),
              cfg.columns.observed.size(), cfg.columns.controlled.size());
  auto report = [](const std::string& label, const std::vector<const Demo*>& demos) {
    std::size_t fmin = SIZE_MAX, fmax = 0, total = 0;
    for (const auto* d : demos) {
      fmin = std::min(fmin, d->frames());
      fmax = std::max(fmax, d->frames());
      total += d->frames();
    }
    std::printf("  %-28s %4zu demos, %7zu frames (%zu-%zu per demo)\n", label.c_str(), demos.size(),
                total, fmin, fmax);
  };
  for (const auto& c : ds.classes)
    report(c, ds.demos_of(c));
  for (const auto& t : ds.transitions) {
    std::vector<const Demo*> v;
    for (const auto& d : ds.switching) {
      if (d.label == t) v.push_back(&d);
    }
    report("switching/" + t, v);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bbip: Blending Bayesian Interaction Primitives, host tools"};
  app.require_subcommand(1);

  SynthOptions synth;
  std::string synth_config;
  auto* s = app.add_subcommand("synth", "write the simulated hug demonstration dataset");
  s->add_option("--out", synth.out, "output dataset directory")->required();
  s->add_option("--seed", synth.seed, "random seed (same seed, same bytes)")->capture_default_str();
  s->add_option("--participants", synth.participants, "people in the training pool")
      ->capture_default_str()
      ->check(CLI::Range(1, 99));
  s->add_option("--demos-per-class", synth.demos_per_class, "demos per person and class")
      ->capture_default_str()
      ->check(CLI::Range(1, 99));
  s->add_option("--switching-demos", synth.switching_demos, "switching demos per transition")
      ->capture_default_str()
      ->check(CLI::Range(0, 999));
  s->add_option("--outlier-fraction", synth.outlier_fraction,
                "fraction of non-switching demos with an injected marker glitch")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  s->add_option("--config", synth_config, "model config naming the robot (default: hug_default)");

  std::string data_dir, data_config;
  auto* d = app.add_subcommand("data", "read a dataset (validating every file) and summarise it");
  d->add_option("--data", data_dir, "dataset directory")->required();
  d->add_option("--config", data_config, "model config (default: hug_default)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*s) return run_synth(synth, synth_config);
    if (*d) return run_data(data_dir, data_config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bbip: error: %s\n", e.what());
    return 1;
  }
  return 2;
}
