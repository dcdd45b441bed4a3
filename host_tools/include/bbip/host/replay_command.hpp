// The replay command: the firmware's controller over recorded demos, written as predictions CSVs
// with a summary printed. `bbip replay` is this command, and so is `bbip-replay`, the replay
// harness on its own (the aarch64 board's build has it: it needs no training libraries).
#pragma once

#include <string>
#include <vector>

#include "bbip/fw/controller.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace bbip::host {

struct ReplayArgs {
  std::string model, demo, out;
  fw::ControllerConfig controller;
  std::vector<float> initial_joints;
};

// Adds the command's options (--model, --demo, --out, --initial-joints and the filter's) to an
// app or a subcommand.
void add_replay_options(CLI::App& app, ReplayArgs& a);
// Runs it: 0 when every demo replayed; throws std::runtime_error on bad input.
int run_replay(const ReplayArgs& a);

}  // namespace bbip::host
