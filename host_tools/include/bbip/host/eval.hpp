// bbip eval: the paper's Table II comparison (B-BIP, BIP, ProMP, LSTM) on any dataset in the
// project's format. docs/results.md shows the output for the default dataset.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace bbip::host {

struct EvalOptions {
  std::filesystem::path data;
  std::filesystem::path config;  // empty: host_tools/config/hug_default.yaml
  std::filesystem::path out;
  std::filesystem::path test_dir;    // empty: the trainer's validation split + data/switching
  std::vector<std::string> methods;  // subset of B-BIP, BIP, ProMP, LSTM; empty = all
  int lstm_epochs = 40;
  std::uint64_t seed = 1;         // the LSTM's training seed
  std::uint64_t filter_seed = 1;  // the firmware filters' noise seed (B-BIP, B-BIP-paper, BIP)
  bool figures = true;
  bool tune = false;  // bbip tune over the training demos first; B-BIP and BIP train with it
};

// Runs the evaluation; writes <out>/per_demo.csv, the traces, results.json, results.md and the
// figures (the last three by host_tools/scripts/eval_report.py). Returns 0 on success.
int run_eval(const EvalOptions& options);

}  // namespace bbip::host
