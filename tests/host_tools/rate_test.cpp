// Demos at any frame rate, with jittered and missing timestamps, replay at the model's tick rate:
// every frame reaches the controller once, at the tick nearest it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bbip/host/dataset.hpp"
#include "bbip/host/model.hpp"
#include "bbip/host/replay.hpp"

namespace {

using namespace bbip::host;

TEST(Rate, JitteredMissingFramesAtFortyHertzReachTheController) {
  const auto blob = read_file_bytes(BBIP_SOURCE_DIR "/codegen/models/hug_default.blob");
  const auto engine = make_replay_engine(blob, bbip::fw::ControllerConfig{});
  ASSERT_EQ(engine->tick_rate_hz(), 120.0);
  const CsvTable full =
      read_csv(BBIP_SOURCE_DIR "/tests/golden/left_high_to_right_high_s01_d01.csv");
  const ReplayResult at120 = engine->run(full);
  // Every third frame (40 Hz), each timestamp moved by up to +-2 ms (a quarter period of the
  // ticks), and 10 frames missing from the middle.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  CsvTable slow = full;
  Eigen::Index n = 0;
  for (Eigen::Index k = 0; k < full.values.rows(); k += 3) {
    if (k / 3 >= 60 && k / 3 < 70) continue;
    slow.values.row(n) = full.values.row(k);
    if (k > 0) slow.values(n, 0) += jitter(rng);
    ++n;
  }
  slow.values.conservativeResize(n, full.values.cols());
  const ReplayResult r = engine->run(slow);
  EXPECT_EQ(r.counters.updates, static_cast<std::uint32_t>(n));  // every frame, once
  EXPECT_EQ(r.counters.ticks, r.counters.updates + r.counters.predict_only);
  EXPECT_NEAR(static_cast<double>(r.rows.size()), static_cast<double>(at120.rows.size()), 3.0);
  // The phase follows time, not frames: tick for tick it stays near the 120 Hz replay's. (With
  // one frame per tick assumed, B-BIP's phase ran three times too fast: 0.85 a fifth of the way
  // in, 0.6 ahead of time.) Measured with the default model: at most 0.088 apart (a third of the
  // updates leave the estimate behind); the bound leaves room for another model, not for the bug.
  double apart = 0.0;
  for (std::size_t k = 0; k < std::min(r.rows.size(), at120.rows.size()); ++k)
    apart = std::max(apart, std::abs(r.rows[k].phase - at120.rows[k].phase));
  std::printf("phase at most %.3f from the 120 Hz replay's\n", apart);
  EXPECT_LT(apart, 0.15);
  std::printf("40 Hz with jitter and a gap: %u of %zu ticks updated, MSE %.5f (120 Hz: %.5f)\n",
              r.counters.updates, r.rows.size(), r.mse, at120.mse);
  EXPECT_LT(r.mse, 2.0 * at120.mse);
}

}  // namespace
