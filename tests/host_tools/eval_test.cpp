// The evaluator's parts: the ProMP baseline, and the replay harness on models of any dimensions.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>

#include "../tools/scratch_dir.hpp"
#include "../tools/toy_dataset.hpp"
#include "bbip/host/config.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/filter_options.hpp"
#include "bbip/host/promp.hpp"
#include "bbip/host/replay.hpp"
#include "bbip/host/train.hpp"

namespace {

namespace fs = std::filesystem;
using namespace bbip::host;

bbip::test::ScratchDir scratch(const std::string& name) {
  return bbip::test::ScratchDir("eval_" + name);
}

struct Toy {
  Dataset data;
  std::vector<const Demo*> demos;
  PrompSettings settings;
};

Toy toy(const fs::path& dir, int classes) {
  bbip::test::write_toy_dataset(dir / "ds", classes, 10, 2, 3, 5);
  Toy t;
  t.data = read_dataset(dir / "ds", {{"o0", "o1"}, {"c0", "c1", "c2"}});
  for (const auto& d : t.data.demos)
    t.demos.push_back(&d);
  t.settings.basis_centres = default_basis_centres(5);
  t.settings.basis_width = 0.03;
  t.settings.measurement_noise = Eigen::VectorXd::Constant(2, 1e-4 * 30);
  return t;
}

double mse(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).array().square().mean();
}

// Predictions are causal: the prediction at frame k is the same when the demo ends at k.
TEST(Promp, PredictionsUseOnlyPastFrames) {
  const auto dir = scratch("causal");
  const Toy t = toy(dir, 2);
  const PrompModel promp(t.demos, t.settings);
  const Demo& d = *t.demos[3];
  const Eigen::MatrixXd full = promp.predict(d);
  for (const Eigen::Index k : {Eigen::Index(0), Eigen::Index(20), d.t.size() / 2}) {
    Demo cut = d;
    cut.t = d.t.head(k + 1);
    cut.observed = d.observed.topRows(k + 1);
    cut.controlled = d.controlled.topRows(k + 1);
    const Eigen::MatrixXd part = promp.predict(cut);
    EXPECT_EQ(part.row(k), full.row(k)) << "frame " << k;
  }
}

// On one smooth class, a held-out demo's response is predicted closely, and near the noise level
// over its last quarter.
TEST(Promp, PredictsAHeldOutDemoOfOneSmoothClass) {
  const auto dir = scratch("cond");
  const Toy t = toy(dir, 1);
  std::vector<const Demo*> train(t.demos.begin(), t.demos.end() - 2);
  const PrompModel promp(train, t.settings);
  const Demo& d = *t.demos.back();
  const Eigen::MatrixXd p = promp.predict(d);
  EXPECT_LT(mse(p, d.controlled), 2e-3);
  // The toy's controlled DoFs are the same curves as the observed, shifted: with the phase
  // right, the error late in the demo is near the noise (0.01^2).
  const Eigen::Index n = d.t.size() / 4;
  EXPECT_LT(mse(p.bottomRows(n), d.controlled.bottomRows(n)), 5e-4);
}

TEST(Promp, RejectsBadInput) {
  const auto dir = scratch("bad");
  const Toy t = toy(dir, 1);
  EXPECT_THROW(PrompModel({t.demos[0]}, t.settings), std::runtime_error);
  PrompSettings s = t.settings;
  s.measurement_noise = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(PrompModel(t.demos, s), std::runtime_error);
  const PrompModel promp(t.demos, t.settings);
  Demo d = *t.demos[0];
  d.observed = Eigen::MatrixXd::Zero(d.t.size(), 3);
  EXPECT_THROW(promp.predict(d), std::runtime_error);
}

// Every frame of a demo reaches the filter, also when its timestamps are written to 6 decimals
// (t = 2.433333 for frame 292 is 0.99996 ticks short of 292 periods: flooring dropped the last
// frame of a third of the default demos).
TEST(ReplayEngine, FeedsEveryFrameOfADemoWithRoundedTimestamps) {
  const auto blob = read_file_bytes(BBIP_SOURCE_DIR "/codegen/models/hug_default.blob");
  const auto engine = make_replay_engine(blob, bbip::fw::ControllerConfig{});
  CsvTable demo = read_csv(BBIP_SOURCE_DIR "/tests/golden/left_high_to_right_high_s01_d01.csv");
  ASSERT_GT(demo.values.rows(), 293);
  for (const Eigen::Index frames : {Eigen::Index{293}, Eigen::Index{121}, Eigen::Index{2}}) {
    CsvTable cut = demo;
    cut.values.conservativeResize(frames, demo.values.cols());
    ASSERT_EQ(cut.values(frames - 1, 0),
              std::round(static_cast<double>(frames - 1) / 120.0 * 1e6) / 1e6);
    const ReplayResult r = engine->run(cut);
    ASSERT_EQ(static_cast<Eigen::Index>(r.rows.size()), frames);
    for (const auto& row : r.rows)
      EXPECT_EQ(row.status, bbip::fw::TickStatus::kUpdated);
  }
}

// The toy's model with `basis` basis functions of width `width`.
TrainedModel toy_model(const Toy& t, int basis, double width) {
  Config cfg;
  cfg.columns = {{"o0", "o1"}, {"c0", "c1", "c2"}};
  cfg.train.basis_count = basis;
  cfg.train.basis_width = width;
  TrainReport rep;
  return train(t.data, cfg, {}, &rep);
}

// A model of other dimensions (2 classes, 2+3 DoFs, 5 basis) replays in the same binary, with
// names and sizes from its blob.
TEST(ReplayEngine, ReplaysAModelOfAnyDimensions) {
  const auto dir = scratch("dims");
  const Toy t = toy(dir, 2);
  const auto model = toy_model(t, 5, 0.03);
  const auto engine = make_replay_engine(model.to_blob(), bbip::fw::ControllerConfig{});
  EXPECT_EQ(engine->controlled_names(), (std::vector<std::string>{"c0", "c1", "c2"}));
  EXPECT_EQ(engine->class_names().size(), 2u);
  const ReplayResult r = engine->run(read_csv(t.demos[0]->path));
  ASSERT_EQ(r.rows.size(), static_cast<std::size_t>(t.demos[0]->t.size()));
  EXPECT_EQ(r.counters.updates, r.rows.size());
  EXPECT_EQ(r.rows.back().controlled.size(), 3u);
  EXPECT_LT(r.mse, 1e-2);
}

// A model larger than the replay's capacities is refused with them named, not loaded.
TEST(ReplayEngine, RefusesAModelBeyondItsCapacities) {
  const auto dir = scratch("too_big");
  const Toy t = toy(dir, 2);
  const auto model = toy_model(t, 40, 0.001);
  try {
    make_replay_engine(model.to_blob(), bbip::fw::ControllerConfig{});
    FAIL() << "a 40-basis model loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the replay takes"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(replay_capacity()), std::string::npos) << e.what();
  }
}

// The evidence name is read in any case; another name is an error.
TEST(ReplayOptions, ClassEvidenceNames) {
  CLI::App app;
  bbip::fw::ControllerConfig upper;
  add_filter_options(app, upper);
  ASSERT_NO_THROW(app.parse("--class-evidence LDA", false));
  EXPECT_EQ(upper.filter.class_evidence, bbip::fw::ClassEvidence::kLda);
  CLI::App app2;
  bbip::fw::ControllerConfig bad;
  add_filter_options(app2, bad);
  EXPECT_THROW(app2.parse("--class-evidence foo", false), CLI::ValidationError);
  CLI::App app3;
  bbip::fw::ControllerConfig limit;
  add_filter_options(app3, limit);
  ASSERT_NO_THROW(app3.parse("--max-observation 3.5 --max-marker-speed 4", false));
  EXPECT_EQ(limit.input.max_abs_observation, 3.5f);
  EXPECT_EQ(limit.input.max_marker_speed, 4.0f);
}

}  // namespace
