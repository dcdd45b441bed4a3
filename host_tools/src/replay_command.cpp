#include "bbip/host/replay_command.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "bbip/host/dataset.hpp"
#include "bbip/host/filter_options.hpp"
#include "bbip/host/model.hpp"
#include "bbip/host/replay.hpp"

namespace bbip::host {

void add_replay_options(CLI::App& app, ReplayArgs& a) {
  app.add_option("--model", a.model, "model blob")->required();
  app.add_option("--demo", a.demo, "a demo CSV, or a directory of them")->required();
  app.add_option("--out", a.out, "predictions CSV (a directory when --demo is one)")->required();
  app.add_option("--initial-joints", a.initial_joints,
                 "the joints' positions (rad, comma-separated) the safety gate starts from, as "
                 "the board's drives report them (default: at rest at the first prediction)")
      ->delimiter(',');
  add_filter_options(app, a.controller);
}

int run_replay(const ReplayArgs& a) {
  namespace fs = std::filesystem;
  const auto engine = make_replay_engine(read_file_bytes(a.model), a.controller);
  if (!a.initial_joints.empty()) engine->set_initial_joints(a.initial_joints);
  std::vector<fs::path> demos;
  const bool dir = fs::is_directory(a.demo);
  if (dir) {
    for (const auto& e : fs::recursive_directory_iterator(a.demo)) {
      if (!e.is_regular_file() || e.path().extension() != ".csv") continue;
      // A CSV whose first column is not `t` is not a demo (a dataset's synth_truth.csv, say):
      // named and left out, before any replay runs.
      std::ifstream f(e.path());
      std::string header;
      std::getline(f, header);
      const std::string first = header.substr(0, header.find(','));
      if (first != "t" && first != "t\r") {
        std::printf("bbip replay: skipping %s: not a demo (its first column is '%s', not 't')\n",
                    e.path().c_str(), first.c_str());
        continue;
      }
      demos.push_back(e.path());
    }
    std::sort(demos.begin(), demos.end());
    fs::create_directories(a.out);
  } else {
    demos.push_back(a.demo);
  }
  if (demos.empty()) throw std::runtime_error(a.demo + ": no .csv demos");
  std::printf("bbip replay: firmware %s, %zu demo(s)\n", engine->model_name().c_str(),
              demos.size());
  double mse_sum = 0;
  int with_truth = 0;
  CommandCheck total;
  long total_ticks = 0, stopped = 0;
  for (const auto& p : demos) {
    const auto table = read_csv(p);
    const ReplayResult r = engine->run(table);
    // lexically_relative, not fs::relative: the latter resolves symlinks, and a directory of
    // symlinked demos would then map each output onto its own input.
    const std::string out = dir ? (fs::path(a.out) / p.lexically_relative(a.demo)).string() : a.out;
    if (fs::exists(out) && fs::equivalent(out, p)) {
      throw std::runtime_error(out + ": output would overwrite its input demo");
    }
    if (dir) fs::create_directories(fs::path(out).parent_path());
    write_replay_csv(out, *engine, r);
    const auto& last = r.rows.back();
    std::printf("  %s: %zu ticks (%u updated, %u predict-only, %u rejected, %u faults)", p.c_str(),
                r.rows.size(), r.counters.updates, r.counters.predict_only,
                r.counters.rejected_non_finite + r.counters.rejected_implausible,
                r.counters.state_faults);
    if (r.mse >= 0) {
      std::printf(", MSE %.5f rad^2", r.mse);
      mse_sum += r.mse;
      ++with_truth;
    }
    std::printf("\n    final phase %.3f, class probabilities", last.phase);
    const auto names = engine->class_names();
    for (std::size_t c = 0; c < names.size(); ++c)
      std::printf(" %s %.3f", names[c].c_str(), last.class_probability[c]);
    std::printf("\n");
    if (engine->gated()) {
      std::printf("    safety gate: ticks passed %u, limited %u, braking %u, held %u, escaping %u",
                  r.gate.passed, r.gate.limited, r.gate.braking, r.gate.held, r.gate.escaping);
      if (r.command_mse >= 0) std::printf("; command MSE %.5f rad^2", r.command_mse);
      const CommandCheck& cc = r.command_check;
      std::printf(
          "; peak speed %.3f, acceleration %.3f x the limits; %d ticks outside a position "
          "limit, %d within a margin",
          cc.worst_speed, cc.worst_acceleration, cc.outside_position_limits, cc.within_margin);
      total.add(cc);
      total_ticks += static_cast<long>(r.rows.size());
      stopped += r.gate.braking + r.gate.held;
      for (const auto& row : r.rows) {
        if (row.gate != bbip::fw::GateState::kBraking && row.gate != bbip::fw::GateState::kHeld)
          continue;
        std::printf("; first stop at t %.3f s: %s, clearance %.3f m%s", row.t,
                    engine->pair_name(row.pair).c_str(), static_cast<double>(row.pair.clearance_m),
                    r.gate.not_converged > 0 ? " (GJK did not converge on some)" : "");
        break;
      }
      std::printf("\n");
    } else {
      std::printf("    safety gate: none (the model has no safety model; predictions unchecked)\n");
    }
  }
  if (with_truth > 1)
    std::printf("  mean MSE over %d demos: %.5f rad^2\n", with_truth, mse_sum / with_truth);
  if (engine->gated() && demos.size() > 1) {
    std::printf(
        "  safety gate over %zu demos, %ld ticks: the command changed on %.1f %% (by %.3f "
        "on the most changed joint, on average), braking or held on %ld; peak speed %.3f and "
        "acceleration %.3f x the limits; %d ticks "
        "outside a position limit, %d within a margin\n",
        demos.size(), total_ticks,
        100.0 * static_cast<double>(total.changed) / static_cast<double>(total_ticks),
        total.deviation_sum / static_cast<double>(total_ticks), stopped, total.worst_speed,
        total.worst_acceleration, total.outside_position_limits, total.within_margin);
  }
  std::printf("  wrote %s\n", a.out.c_str());
  return 0;
}

}  // namespace bbip::host
