// The board application's schedule on the simulated clock (board_rig.hpp): deadlines at start +
// k periods, a slow tick detected as an overrun, reported, its missed deadlines skipped, and the
// ticks after it on the grid again. Time moves only when a tick waits or a test injects delay, so
// every check is exact.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "board_rig.hpp"

namespace {

using namespace bbip;
using namespace bbip::test;

// A slow tick, injected through the watchdog's kick (inside the tick: after the filter, before
// the frames go out).
class SlowTick final : public hal::Watchdog {
 public:
  explicit SlowTick(hal::SimulatedClock* c) : clock(c) {}
  void kick() override {
    clock->advance(delay);
    delay = 0;
  }
  void disarm() override {}
  hal::SimulatedClock* clock;
  std::int64_t delay = 0;
};

// The TICK frames the firmware sent from log index `from` on: (deadline slot, flags).
std::vector<std::pair<std::uint32_t, std::uint8_t>> tick_frames(const hal::MemoryBus& bus,
                                                                std::size_t from) {
  std::vector<std::pair<std::uint32_t, std::uint8_t>> r;
  for (std::size_t i = from; i < bus.log().size(); ++i) {
    const CanFrame& f = bus.log()[i];
    if (f.id != board::id::kTick) continue;
    const std::uint32_t slot =
        static_cast<std::uint32_t>(f.data[0]) | static_cast<std::uint32_t>(f.data[1]) << 8 |
        static_cast<std::uint32_t>(f.data[2]) << 16 | static_cast<std::uint32_t>(f.data[3]) << 24;
    r.emplace_back(slot, f.data[6]);
  }
  return r;
}

struct SlowRig {
  Rig rig;
  SlowTick slow{&rig.clock};
  board::BoardApp<fw::DefaultShape> app{&rig.ctrl, rig.firmware_port, &rig.clock,
                                        &slow,     nullptr,           rig.config};
  SlowRig() { EXPECT_TRUE(app.start()); }
};

TEST(Timing, OverrunIsCountedReportedAndTheScheduleKept) {
  SlowRig s;
  board::BoardApp<fw::DefaultShape>& app = s.app;
  const std::int64_t period = app.period_ns();
  const std::int64_t grid = app.next_deadline_ns();
  for (int k = 0; k < 5; ++k)
    app.run_once();
  EXPECT_EQ(app.counters().overruns, 0u);
  s.slow.delay = 3 * period + period / 2;  // this tick takes three and a half periods
  app.run_once();
  EXPECT_EQ(app.counters().overruns, 1u);
  EXPECT_EQ(app.counters().missed_deadlines, 2u) << "two deadlines skipped, the third ran late";
  const std::size_t before = s.rig.bus.log().size();
  app.run_once();  // the late one: its TICK frame says so
  const auto late = tick_frames(s.rig.bus, before);
  ASSERT_EQ(late.size(), 1u);
  EXPECT_NE(late[0].second & board::tick_flag::kOverrun, 0) << "the overrun is reported";
  EXPECT_EQ(late[0].first, 8u) << "slots 6 and 7 were skipped: it ran in slot 8";
  const std::size_t after = s.rig.bus.log().size();
  for (int k = 0; k < 10; ++k)
    app.run_once();
  EXPECT_EQ((app.next_deadline_ns() - grid) % period, 0) << "deadlines stay on the grid";
  EXPECT_EQ(app.counters().overruns, 1u) << "the ticks after it are on time";
  EXPECT_EQ(app.counters().ticks, 17u);
  const auto on_time = tick_frames(s.rig.bus, after);
  ASSERT_EQ(on_time.size(), 10u);
  for (std::size_t k = 0; k < on_time.size(); ++k) {
    EXPECT_EQ(on_time[k].first, 9u + k) << "one slot per tick after the late one";
    EXPECT_EQ(on_time[k].second & board::tick_flag::kOverrun, 0);
  }
}

// A tick may use its whole period: ending on the next deadline is on time, a nanosecond later
// is an overrun (and the next tick runs at once, late, on the deadline it almost missed).
TEST(Timing, ATickMayEndOnTheNextDeadlineButNotAfterIt) {
  SlowRig s;
  board::BoardApp<fw::DefaultShape>& app = s.app;
  const std::int64_t period = app.period_ns();
  app.run_once();
  s.slow.delay = period;
  app.run_once();
  EXPECT_EQ(app.counters().overruns, 0u);
  s.slow.delay = period + 1;
  app.run_once();
  EXPECT_EQ(app.counters().overruns, 1u);
  EXPECT_EQ(app.counters().missed_deadlines, 0u) << "late by a nanosecond: no deadline missed";
  app.run_once();
  app.run_once();
  EXPECT_EQ(app.counters().overruns, 1u);
}

// Woken a whole period or more late (the process was not scheduled): an overrun at the tick's
// start; of the deadlines it slept through, the last is run (late) and the others skipped; the
// grid kept.
TEST(Timing, AWakeUpPeriodsLateSkipsTheMissedDeadlines) {
  SlowRig s;
  board::BoardApp<fw::DefaultShape>& app = s.app;
  const std::int64_t period = app.period_ns();
  const std::int64_t grid = app.next_deadline_ns();
  app.run_once();
  s.rig.clock.advance(2 * period + period / 4);  // asleep past the next two deadlines
  app.run_once();
  EXPECT_EQ(app.counters().overruns, 1u);
  EXPECT_EQ(app.counters().missed_deadlines, 1u) << "one skipped, the second run late";
  EXPECT_EQ((app.next_deadline_ns() - grid) % period, 0);
  app.run_once();
  EXPECT_EQ(app.counters().overruns, 1u);
}

// A whole hug through the board at 120 Hz: every tick in its own slot, one after the other, no
// overrun, and the time between SYNCs exactly one period.
TEST(Timing, AHugRunsOneTickPerSlot) {
  Rig rig;
  ASSERT_TRUE(rig.run_until(AppState::kReady, 120));
  const auto samples = demo_samples();
  const std::size_t from = rig.bus.log().size();
  const std::int64_t t0 = rig.clock.now_ns();
  for (std::size_t k = 0; k < samples.size(); ++k) {
    rig.send_sample(samples[k].data(), static_cast<std::uint16_t>(k));
    rig.tick();
  }
  EXPECT_EQ(rig.app.counters().overruns, 0u);
  const auto ticks = tick_frames(rig.bus, from);
  ASSERT_EQ(ticks.size(), samples.size());
  for (std::size_t k = 1; k < ticks.size(); ++k)
    ASSERT_EQ(ticks[k].first, ticks[k - 1].first + 1) << "tick " << k;
  EXPECT_EQ(rig.clock.now_ns() - t0,
            static_cast<std::int64_t>(samples.size()) * rig.app.period_ns())
      << "each tick one period after the one before";
}

}  // namespace
