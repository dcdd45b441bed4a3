// The two shapes of the filter give the same tick bit for bit: the exact-size controller (the
// flash image) and the replay harness's capacity shape (any model, sizes read at init), over a
// switching demo with a gap, a NaN and an impossible value in it, on three models of different
// dimensions and with both class evidences.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "bbip/fw/controller.hpp"
#include "bbip/fw/shape.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/replay.hpp"
#include "bbip/model/hug_default/model_dims.hpp"
#include "bbip/model/hug_default_bip/model_dims.hpp"
#include "bbip/model/toy/model_dims.hpp"

namespace {

using bbip::fw::TickStatus;

bool same_bits(float a, double b) {
  const auto f = static_cast<float>(b);
  return std::memcmp(&a, &f, sizeof a) == 0;
}

// Replays `csv` (5 frames dropped from a quarter in, a NaN at half, 42 m at three quarters) through
// both shapes.
template <typename Dims>
void expect_same_ticks(const std::uint8_t* blob, std::size_t size, const std::string& csv,
                       const bbip::fw::ControllerConfig& config) {
  const bbip::host::CsvTable demo = bbip::host::read_csv(csv);
  const Eigen::Index frames = demo.values.rows();
  ASSERT_GT(frames, 40);
  const Eigen::Index gap = frames / 4, nan_at = frames / 2, far_at = 3 * frames / 4;
  std::vector<int> cols;
  for (const char* n : Dims::kObservedNames)
    cols.push_back(demo.column(n));
  bbip::host::CsvTable changed = demo;
  changed.values(nan_at, cols[0]) = std::nan("");
  changed.values(far_at, cols[1]) = 42.0;
  Eigen::MatrixXd kept(frames - 5, demo.values.cols());
  kept << changed.values.topRows(gap), changed.values.bottomRows(frames - gap - 5);
  changed.values = kept;

  const auto engine = bbip::host::make_replay_engine({blob, blob + size}, config);
  const bbip::host::ReplayResult r = engine->run(changed);
  ASSERT_EQ(static_cast<Eigen::Index>(r.rows.size()), frames);

  using Exact = bbip::fw::Controller<bbip::fw::ExactShape<Dims>, float>;
  auto exact = std::make_unique<Exact>();
  ASSERT_EQ(exact->init(blob, size, config), bbip::blob::Status::kOk);
  int rejected = 0, missing = 0;
  for (Eigen::Index k = 0; k < frames; ++k) {
    float y[Dims::kObserved];
    for (int o = 0; o < Dims::kObserved; ++o)
      y[o] = static_cast<float>(demo.values(k, cols[static_cast<std::size_t>(o)]));
    y[0] = k == nan_at ? std::nanf("") : y[0];
    y[1] = k == far_at ? 42.0f : y[1];
    typename Exact::Output out;
    const bool have = k < gap || k >= gap + 5;
    const TickStatus st = exact->tick(have ? y : nullptr, &out);
    const auto& row = r.rows[static_cast<std::size_t>(k)];
    ASSERT_EQ(st, row.status) << "tick " << k;
    missing += st == TickStatus::kPredictOnly ? 1 : 0;
    rejected += st == TickStatus::kRejectedNonFinite || st == TickStatus::kRejectedImplausible;
    for (int j = 0; j < Dims::kControlled; ++j) {
      ASSERT_TRUE(same_bits(out.prediction.controlled[static_cast<std::size_t>(j)],
                            row.controlled[static_cast<std::size_t>(j)]))
          << "tick " << k << " controlled " << j;
    }
    for (int c = 0; c < Dims::kClasses; ++c) {
      ASSERT_TRUE(same_bits(out.prediction.class_probability[static_cast<std::size_t>(c)],
                            row.class_probability[static_cast<std::size_t>(c)]))
          << "tick " << k << " class " << c;
    }
    ASSERT_TRUE(same_bits(out.prediction.phase, row.phase)) << "tick " << k;
    ASSERT_TRUE(same_bits(out.prediction.phase_velocity, row.phase_velocity)) << "tick " << k;
    ASSERT_TRUE(same_bits(out.prediction.phase_spread, row.phase_spread)) << "tick " << k;
    for (int j = 0; j < Dims::kControlled; ++j) {
      ASSERT_TRUE(same_bits(out.gate.command[static_cast<std::size_t>(j)],
                            row.command[static_cast<std::size_t>(j)]))
          << "tick " << k << " command " << j;
    }
    ASSERT_EQ(out.gate.state, row.gate) << "tick " << k;
  }
  EXPECT_EQ(missing, 5);
  EXPECT_EQ(rejected, 2);
}

const std::string kGolden = BBIP_SOURCE_DIR "/tests/golden/left_high_to_right_high_s01_d01.csv";

TEST(Shapes, ExactAndCapacityAgreeOnTheDefaultModel) {
  namespace m = bbip::model::hug_default;
  expect_same_ticks<m::Dims>(m::kBlob, m::kBlobSize, kGolden, {});
  bbip::fw::ControllerConfig paper;  // the paper's LDA evidence, per frame
  paper.filter.class_evidence = bbip::fw::ClassEvidence::kLda;
  paper.filter.class_smoothing_ticks = 0.0f;
  paper.filter.phase_lookahead_ticks = 3.0f;
  expect_same_ticks<m::Dims>(m::kBlob, m::kBlobSize, kGolden, paper);
}

TEST(Shapes, ExactAndCapacityAgreeOnOneClass) {
  namespace m = bbip::model::hug_default_bip;
  expect_same_ticks<m::Dims>(m::kBlob, m::kBlobSize, kGolden, {});
}

TEST(Shapes, ExactAndCapacityAgreeOnTheToyModel) {
  namespace m = bbip::model::toy;
  expect_same_ticks<m::Dims>(m::kBlob, m::kBlobSize, BBIP_TOY_DATASET "/k0/d000.csv", {});
}

}  // namespace
