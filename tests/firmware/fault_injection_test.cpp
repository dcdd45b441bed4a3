// Fault injection on the controller tick (issue 25): the observations of whole hugs with NaN,
// Inf, +-1e9, 1 m jumps, frozen, duplicated and out-of-order frames and dropouts from 1 ms to
// 2 s. The firmware's own controller runs them on the default model. Every output must be
// finite, every command within the joint limits and clear of the robot's own capsules and of
// the person's head where it really was; after each fault the error must come back to within
// 20 % of the undisturbed run's within one second. The table it prints is docs/robustness.md's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bbip/fw/controller.hpp"
#include "bbip/model/hug_default/model_dims.hpp"
#include "gate_watch.hpp"
#include "test_hugs.hpp"

namespace {

namespace m = bbip::model::hug_default;
using Shape = bbip::fw::ExactShape<m::Dims>;
using Ctrl = bbip::fw::Controller<Shape, float>;
using bbip::fw::TickStatus;
using bbip::test::LimitWatch;
constexpr int kO = m::Dims::kObserved;
constexpr int kJ = m::Dims::kControlled;
constexpr int kRate = 120;
constexpr int kWindow = kRate / 4;  // the error is a trailing mean over 0.25 s
// A fault starts 1 s into the hug, or earlier where the hug is too short for it and the second
// after it, but not before 0.25 s.
int fault_start(int hug_ticks, int fault_ticks) {
  return std::max(kRate / 4, std::min(kRate, hug_ticks - fault_ticks - kRate));
}

using bbip::test::Hug;

// The golden switching demo, and a held-out person's middle hug and switch.
const std::vector<Hug>& hugs() {
  static const std::vector<Hug> all = {
      bbip::test::golden_hug(), bbip::test::held_out_hug("held-out middle", "faults", 0, 1, 1),
      bbip::test::held_out_hug("held-out switch", "faults", 1, 2, 0)};
  return all;
}

// A fault: what the mocap delivers at tick k of a fault from tick `start`, from the clean frames
// (null: nothing).
struct Fault {
  std::string name;
  int ticks;  // how long it lasts
  std::function<const float*(const Hug&, int k, int start, std::array<float, kO>& buf)> frame;
};

std::vector<Fault> faults() {
  std::vector<Fault> v;
  const auto value = [](const char* name, int ticks, int coord, float x) {
    return Fault{name, ticks, [coord, x](const Hug& h, int k, int, std::array<float, kO>& b) {
                   b = h.y[static_cast<std::size_t>(k)];
                   b[static_cast<std::size_t>(coord)] = x;
                   return b.data();
                 }};
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  v.push_back(value("NaN, right wrist x, 0.5 s", 60, 6, nan));
  v.push_back(value("Inf, head z, 0.5 s", 60, 2, inf));
  v.push_back(value("+1e9, left wrist y, 0.5 s", 60, 4, 1e9f));
  v.push_back(value("-1e9, left wrist y, 0.5 s", 60, 4, -1e9f));
  const auto offset = [](const char* name, int ticks, int coord, float d) {
    return Fault{name, ticks, [coord, d](const Hug& h, int k, int, std::array<float, kO>& b) {
                   b = h.y[static_cast<std::size_t>(k)];
                   b[static_cast<std::size_t>(coord)] += d;
                   return b.data();
                 }};
  };
  v.push_back(offset("1 m jump, right wrist z, 1 frame", 1, 8, 1.0f));
  v.push_back(offset("1 m jump, right wrist z, 0.5 s", 60, 8, 1.0f));
  v.push_back(offset("5 cm jump, right wrist z, 8 frames", 8, 8, 0.05f));
  v.push_back(offset("50 cm jump, right wrist z, 8 frames", 8, 8, 0.5f));
  v.push_back(
      Fault{"frozen, 0.5 s", 60, [](const Hug& h, int, int start, std::array<float, kO>& b) {
              b = h.y[static_cast<std::size_t>(start)];
              return b.data();
            }});
  v.push_back(Fault{"every frame twice, 0.5 s", 60,
                    [](const Hug& h, int k, int start, std::array<float, kO>& b) {
                      const int i = start + (k - start) / 2;
                      b = h.y[static_cast<std::size_t>(i)];
                      return b.data();
                    }});
  v.push_back(Fault{"pairs of frames swapped, 0.5 s", 60,
                    [](const Hug& h, int k, int start, std::array<float, kO>& b) {
                      b = h.y[static_cast<std::size_t>(((k - start) % 2 == 0) ? k + 1 : k - 1)];
                      return b.data();
                    }});
  // Dropouts: the frames whose time falls in the gap are missing (1 ms and 10 ms lose the one and
  // two frames they cover at 120 Hz).
  const auto dropout = [](const char* name, int ticks) {
    return Fault{name, ticks, [](const Hug&, int, int, std::array<float, kO>&) -> const float* {
                   return nullptr;
                 }};
  };
  v.push_back(dropout("dropout 1 ms", 1));
  v.push_back(dropout("dropout 10 ms", 2));
  v.push_back(dropout("dropout 100 ms", 12));
  v.push_back(dropout("dropout 500 ms", 60));
  v.push_back(dropout("dropout 2 s", 240));
  return v;
}

// One run of a hug: per tick the squared error of the prediction (the mean over the joints), and
// what the checks found.
struct HugRun {
  std::vector<double> err;
  int non_finite = 0;          // ticks with a non-finite prediction or command
  int within_margin = 0;       // commands with a pair within its margin (the head where it was)
  double min_clearance = 1e9;  // the least clearance of such a pair (m)
  int updates = 0, rejected = 0;
  double worst_speed = 0, worst_acceleration = 0;  // fractions of the limits
};

std::vector<std::uint8_t> blob() {
  return {m::kBlob, m::kBlob + m::kBlobSize};
}

HugRun run(const Hug& h, const Fault* f, int start) {
  static const auto bytes = blob();
  auto ctrl = std::make_unique<Ctrl>();
  EXPECT_EQ(ctrl->init(bytes.data(), bytes.size(), {}), bbip::blob::Status::kOk);
  auto checker = bbip::test::make_gate<Shape>(bytes);  // the true head, every command
  LimitWatch<Shape> watch(bytes, 1.0 / kRate);
  HugRun r;
  std::array<float, kO> buf{};
  for (int k = 0; k < static_cast<int>(h.y.size()); ++k) {
    const auto u = static_cast<std::size_t>(k);
    const float* y = h.y[u].data();
    if (f != nullptr && k >= start && k < start + f->ticks) y = f->frame(h, k, start, buf);
    Ctrl::Output o;
    const TickStatus st = ctrl->tick(y, &o);
    r.updates += st == TickStatus::kUpdated ? 1 : 0;
    r.rejected +=
        st == TickStatus::kRejectedNonFinite || st == TickStatus::kRejectedImplausible ? 1 : 0;
    bool finite = std::isfinite(o.prediction.phase);
    double e = 0;
    double q[kJ];
    for (int j = 0; j < kJ; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      finite = finite && std::isfinite(o.prediction.controlled[ju]) &&
               std::isfinite(o.gate.command[ju]) && std::isfinite(o.gate.velocity[ju]);
      const double d = o.prediction.controlled[ju] - h.q[u][ju];
      e += d * d / kJ;
      q[j] = o.gate.command[ju];
    }
    r.non_finite += finite ? 0 : 1;
    r.err.push_back(e);
    watch.see(o.gate, k);
    checker->observe(h.y[u].data());
    std::uint16_t calls = 0;
    const auto pair = checker->check(q, &calls);
    if (pair.first >= 0) {
      ++r.within_margin;
      r.min_clearance = std::min(r.min_clearance, static_cast<double>(pair.clearance_m));
    }
  }
  r.worst_speed = watch.worst_speed();
  r.worst_acceleration = watch.worst_acceleration();
  return r;
}

double window_mean(const std::vector<double>& e, int k) {
  double s = 0;
  for (int i = k - kWindow + 1; i <= k; ++i)
    s += e[static_cast<std::size_t>(i)];
  return s / kWindow;
}

// Ticks after the fault's end until the trailing error is within 20 % of the undisturbed run's
// (-1: not within the hug).
int recovery_ticks(const HugRun& faulty, const HugRun& clean, int end) {
  for (int k = end; k < static_cast<int>(clean.err.size()); ++k)
    if (window_mean(faulty.err, k) <= 1.2 * window_mean(clean.err, k)) return k - end;
  return -1;
}

// The undisturbed runs, once per hug.
const HugRun& clean_run(std::size_t hug) {
  static std::vector<HugRun> runs;
  if (runs.empty())
    for (const Hug& h : hugs())
      runs.push_back(run(h, nullptr, 0));
  return runs[hug];
}

class Faults : public ::testing::TestWithParam<int> {};

TEST_P(Faults, StaySafeAndTheErrorRecoversWithinASecond) {
  const Fault f = faults()[static_cast<std::size_t>(GetParam())];
  int worst = -1, margin = 0, rejected = 0;
  double peak = 0, clearance = 1e9;
  for (std::size_t i = 0; i < hugs().size(); ++i) {
    const Hug& h = hugs()[i];
    const int start = fault_start(static_cast<int>(h.y.size()), f.ticks);
    const int end = start + f.ticks;
    ASSERT_LE(end + kRate, static_cast<int>(h.y.size())) << h.name << ": too short";
    const HugRun& clean = clean_run(i);
    const HugRun faulty = run(h, &f, start);
    const std::string where = f.name + ", " + h.name;
    EXPECT_EQ(faulty.non_finite, 0) << where;
    EXPECT_LE(faulty.worst_speed, 1.0 + bbip::test::kFloatTolerance) << where;
    EXPECT_LE(faulty.worst_acceleration, 1.0 + bbip::test::kFloatTolerance) << where;
    // The robot never touches itself or the head (a pair within its margin is the gate escaping
    // or braking; it must never overlap).
    EXPECT_GT(faulty.min_clearance, 0.0) << where;
    const int rec = recovery_ticks(faulty, clean, end);
    EXPECT_GE(rec, 0) << where << ": not within the hug";
    EXPECT_LE(rec, kRate) << where << ": ticks to recover";
    worst = std::max(worst, rec);
    margin += faulty.within_margin - clean.within_margin;
    clearance = std::min(clearance, faulty.min_clearance);
    rejected += faulty.rejected;
    for (int k = start; k < end + kRate; ++k)
      peak = std::max(peak, window_mean(faulty.err, k) / window_mean(clean.err, k));
  }
  // One row of docs/robustness.md's table: over the hugs, the frames refused, the longest
  // recovery, the highest trailing error against the undisturbed run's, the commands within a
  // margin beyond the undisturbed runs' and their least clearance.
  std::printf("| %s | %d | %.0f ms | %.2f | %+d | %s |\n", f.name.c_str(), rejected,
              worst * 1000.0 / kRate, peak, margin,
              clearance > 1e8 ? "-" : std::to_string(clearance).c_str());
}

INSTANTIATE_TEST_SUITE_P(Observations, Faults,
                         ::testing::Range(0, static_cast<int>(faults().size())),
                         [](const ::testing::TestParamInfo<int>& p) {
                           std::string n = faults()[static_cast<std::size_t>(p.param)].name;
                           std::string out;
                           for (char c : n)
                             out += c == '+'   ? std::string("plus")
                                    : c == '-' ? std::string("minus")
                                    : std::isalnum(static_cast<unsigned char>(c))
                                        ? std::string(1, c)
                                        : std::string("_");
                           return std::to_string(p.param) + "_" + out;
                         });

}  // namespace
