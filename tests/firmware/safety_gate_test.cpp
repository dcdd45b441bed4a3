// The safety gate (issue 21; firmware/include/bbip/fw/safety_gate.hpp) on the default model's
// safety model: the demonstrated hugs pass it, the limits hold whatever the prediction does, a
// step is approached smoothly, a prediction pushed into the torso or the person's head is stopped
// and the pair named, and the verifier refuses a safety model that does not hold together.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bbip/blob/writer.hpp"
#include "bbip/fw/controller.hpp"
#include "bbip/fw/safety_gate.hpp"
#include "bbip/fw/shape.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/model.hpp"
#include "bbip/host/synth.hpp"
#include "bbip/host/urdf_model.hpp"
#include "bbip/model/hug_default/model_dims.hpp"
#include "gate_watch.hpp"

namespace {

namespace m = bbip::model::hug_default;
namespace s = bbip::blob::safety;
using Shape = bbip::fw::ExactShape<m::Dims>;
using Gate = bbip::fw::SafetyGate<Shape>;
using bbip::fw::GateState;
constexpr int kJ = m::Dims::kControlled;
constexpr int kO = m::Dims::kObserved;

// Capsule indices of the default robot (bbip inspect codegen/models/hug_default.blob).
constexpr int kTorso = 1;
constexpr int kLeftFirst = 3, kLeftLast = 12;

const std::vector<std::uint8_t>& default_bytes() {
  static const std::vector<std::uint8_t> bytes(m::kBlob, m::kBlob + m::kBlobSize);
  return bytes;
}
bbip::blob::ModelView default_view() {
  return bbip::test::view_of(default_bytes());
}
std::unique_ptr<Gate> make_gate() {
  return bbip::test::make_gate<Shape>(default_bytes());
}

using Limits = bbip::test::Limits<Shape>;
Limits limits() {
  return bbip::test::limits<Shape>(default_view());
}
using LimitWatch = bbip::test::LimitWatch<Shape>;
using bbip::test::kFloatTolerance;

TEST(SafetyGate, TheDefaultModelCarriesTheSafetyModel) {
  const auto v = default_view();
  ASSERT_TRUE(v.has_safety());
  EXPECT_EQ(v.minor, 3);
  EXPECT_EQ(v.capsules.rows(), 23u);  // pedestal, torso, head, 10 per arm
  EXPECT_EQ(v.keepout_dofs.size(), 3u);
  EXPECT_STREQ(v.dof_names.at(v.keepout_dofs[0]), "head_x");
  const auto g = make_gate();
  EXPECT_TRUE(g->enabled());
  EXPECT_EQ(g->pairs(), static_cast<int>(v.collision_pairs.rows()));
}

// The robot of every demonstration of home people, switching or not, keeps every margin and the
// keep-out with the person's own head: the safety model admits what the robot was shown to do
// (docs/safety.md, "The defaults"), and its speeds and accelerations are within the limits. The
// held-out people's robot is counted, not required: measured once, in docs/safety.md.
TEST(SafetyGate, DemonstratedHugsPassTheChecks) {
  const auto robot = bbip::host::load_default_robot();
  auto gate = make_gate();
  const Limits l = limits();
  for (const auto pop : {bbip::host::Population::kHome, bbip::host::Population::kHeldOut}) {
    const bbip::host::HugSimulator sim(robot, 120.0, pop);
    int frames = 0, within = 0, demos_within = 0;
    double fastest = 0, hardest = 0, nearest_head = 1e9;
    for (int n = 0; n < 24; ++n) {
      const int from = n % 3;
      const int to = n < 18 ? from : (from == 0 ? 2 : 0);
      const auto d = sim.generate(77, "safety", n % 6, n, from, to, false, 0.0);
      const Eigen::MatrixXd& t = d.table;
      bool hit = false;
      gate->reset();
      for (Eigen::Index k = 0; k < t.rows(); ++k) {
        double y[kO], q[kJ];
        for (int o = 0; o < kO; ++o)
          y[o] = t(k, 1 + o);
        for (int j = 0; j < kJ; ++j)
          q[j] = t(k, 1 + kO + j);
        gate->observe(y);
        std::uint16_t calls = 0;
        const auto r = gate->check(q, &calls);
        within += r.first >= 0 ? 1 : 0;
        hit = hit || r.first >= 0;
        if (pop == bbip::host::Population::kHome) {
          EXPECT_LT(r.first, 0) << "demo " << n << " frame " << k << ": pair " << r.first << "-"
                                << r.second << " clearance " << r.clearance_m;
        }
        const auto& h = gate->placed(gate->capsules());
        for (int i = kLeftFirst; i < gate->capsules(); ++i) {
          const auto& a = gate->placed(i);
          nearest_head =
              std::min(nearest_head, bbip::fw::segment_distance(a.a, a.b, h.a, h.a) - a.radius);
        }
        ++frames;
        if (k >= 2) {
          for (int j = 0; j < kJ; ++j) {
            const double v = (t(k, 1 + kO + j) - t(k - 1, 1 + kO + j)) * 120.0;
            const double v0 = (t(k - 1, 1 + kO + j) - t(k - 2, 1 + kO + j)) * 120.0;
            fastest = std::max(fastest, std::abs(v) / l.vmax[j]);
            hardest = std::max(hardest, std::abs(v - v0) * 120.0 / l.amax[j]);
          }
        }
      }
      demos_within += hit ? 1 : 0;
    }
    std::printf(
        "%s people: 24 demos, %d frames, %d frames in %d demos within a margin; the arms' "
        "surface within %.3f m of the head marker; peak speed %.2f, acceleration %.2f x "
        "the limits\n",
        pop == bbip::host::Population::kHome ? "home" : "held-out", frames, within, demos_within,
        nearest_head, fastest, hardest);
    if (pop == bbip::host::Population::kHome) {
      EXPECT_LE(fastest, 1.0);
      EXPECT_LE(hardest, 1.0);
    }
  }
}

// Whatever the prediction does (noise, jumps anywhere, beyond the limits, NaN), every command is
// within the position limits, every velocity within its limit, every change of velocity within
// the acceleration limit, and the state machine goes through its states.
TEST(SafetyGate, LimitsHoldWhateverThePredictionDoes) {
  auto gate = make_gate();
  const Limits l = limits();
  LimitWatch watch(limits(), 1.0 / 120.0);
  std::mt19937_64 rng(2121);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  float target[kJ];
  for (int j = 0; j < kJ; ++j)
    target[j] = static_cast<float>(0.5 * (l.lower[j] + l.upper[j]));
  int states[6] = {};
  float y[kO] = {0.75f, 0.0f, 1.0f, 0.5f, -0.3f, 0.2f, 0.5f, 0.2f, 0.2f};
  for (int k = 0; k < 20000; ++k) {
    if (k % 240 == 0) {  // a jump, sometimes far beyond the limits
      for (int j = 0; j < kJ; ++j) {
        const double span = l.upper[j] - l.lower[j];
        target[j] = static_cast<float>(l.lower[j] - 0.5 + (span + 1.0) * unit(rng));
      }
    }
    float pred[kJ];
    for (int j = 0; j < kJ; ++j)
      pred[j] = static_cast<float>(target[j] + noise(rng));
    if (k % 1000 < 5) pred[k % kJ] = std::nanf("");  // a non-finite prediction
    bbip::fw::GateOutput<Shape> o;
    const GateState st = gate->step(pred, (k / 500) % 2 == 0 ? y : nullptr, &o);
    ++states[static_cast<int>(st)];
    watch.see(o, k);
  }
  std::printf(
      "passed %d, limited %d, braking %d, held %d; peak speed %.6f, acceleration %.6f x "
      "the limits\n",
      states[0], states[1], states[2], states[3], watch.worst_speed(), watch.worst_acceleration());
  EXPECT_LE(watch.worst_speed(), 1.0 + kFloatTolerance);
  EXPECT_LE(watch.worst_acceleration(), 1.0 + kFloatTolerance) << watch.where();
  EXPECT_GT(states[1], 0);
  EXPECT_GT(states[2] + states[3], 0);  // some jumps land in collision
  EXPECT_EQ(states[4], 0);
}

// A step of 1 rad on one joint: the velocity ramps up at the acceleration limit, cruises at the
// velocity limit, ramps down and arrives without overshoot, in about the time of that trapezoid.
TEST(SafetyGate, AStepIsApproachedSmoothly) {
  auto gate = make_gate();
  const Limits l = limits();
  const double dt = 1.0 / 120.0;
  float start[kJ];
  for (int j = 0; j < kJ; ++j)
    start[j] = 0.0f;
  start[3] = 1.0f;   // left_e1 bent (the zero pose is not a hug, but it is clear)
  start[10] = 1.0f;  // right_e1
  start[1] = -0.5f;
  start[8] = -0.5f;
  gate->reset(start);
  float pred[kJ];
  for (int j = 0; j < kJ; ++j)
    pred[j] = start[j];
  pred[0] = start[0] + 1.0f;  // left_s0 by 1 rad
  LimitWatch watch(limits(), dt);
  int arrived = -1;
  double overshoot = 0;
  for (int k = 0; k < 240; ++k) {
    bbip::fw::GateOutput<Shape> o;
    const GateState st = gate->step(pred, static_cast<const float*>(nullptr), &o);
    ASSERT_NE(st, GateState::kBraking) << "tick " << k;
    watch.see(o, k);
    overshoot = std::max(overshoot, static_cast<double>(o.command[0] - pred[0]));
    if (arrived < 0 && st == GateState::kPassed) arrived = k;
  }
  const double ideal = 1.0 / l.vmax[0] + l.vmax[0] / l.amax[0];  // the trapezoid, s
  std::printf("arrived after %d ticks (trapezoid %.1f ticks), overshoot %.3g rad\n", arrived,
              ideal / dt, overshoot);
  ASSERT_GE(arrived, 0);
  EXPECT_LE(arrived * dt, 1.1 * ideal);
  EXPECT_GE(arrived * dt, 0.95 * ideal);
  EXPECT_LE(overshoot, 1e-6);
  EXPECT_NEAR(watch.worst_speed(), 1.0, 1e-6);  // it did cruise at the limit
  EXPECT_LE(watch.worst_acceleration(), 1.0 + kFloatTolerance);
}

// A clear configuration, and one of the left arm in the torso (found by a seeded search).
struct BadCase {
  float safe[kJ], bad[kJ];
};
BadCase left_arm_into_the_torso(Gate& gate) {
  const Limits l = limits();
  std::mt19937_64 rng(7);
  BadCase c{};
  for (int j = 0; j < kJ; ++j)
    c.safe[j] = 0.0f;
  c.safe[1] = -0.5f;
  c.safe[8] = -0.5f;
  c.safe[3] = 1.0f;
  c.safe[10] = 1.0f;
  double q[kJ];
  for (int j = 0; j < kJ; ++j)
    q[j] = c.safe[j];
  std::uint16_t calls = 0;
  EXPECT_LT(gate.check(q, &calls).first, 0);
  for (int tries = 0; tries < 100000; ++tries) {
    for (int j = 0; j < 7; ++j)
      q[j] = l.lower[j] + (l.upper[j] - l.lower[j]) * std::uniform_real_distribution<>(0, 1)(rng);
    const auto r = gate.check(q, &calls);
    if (r.first == kTorso && r.second >= kLeftFirst && r.second <= kLeftLast) {
      for (int j = 0; j < kJ; ++j)
        c.bad[j] = static_cast<float>(q[j]);
      return c;
    }
  }
  ADD_FAILURE() << "no left-arm configuration in the torso found";
  return c;
}

// The prediction jumps into the torso and stays there: the gate brakes, holds, reports the torso
// and the left-arm capsule, never commands a configuration within the margin, and once the
// prediction is clear again it resumes from rest, within the limits.
TEST(SafetyGate, APredictionPushedIntoTheTorsoIsStopped) {
  auto gate = make_gate();
  const BadCase c = left_arm_into_the_torso(*gate);
  gate->reset(c.safe);
  LimitWatch watch(limits(), 1.0 / 120.0);
  int braking = 0, held = 0, first_stop = -1;
  bbip::fw::PairReport pair{};
  for (int k = 0; k < 480; ++k) {
    const float* pred = k < 360 ? c.bad : c.safe;
    bbip::fw::GateOutput<Shape> o;
    const GateState st = gate->step(pred, static_cast<const float*>(nullptr), &o);
    watch.see(o, k);
    double q[kJ];
    for (int j = 0; j < kJ; ++j)
      q[j] = o.command[static_cast<std::size_t>(j)];
    std::uint16_t calls = 0;
    ASSERT_LT(gate->check(q, &calls).first, 0) << "tick " << k << ": command within the margin";
    if (st == GateState::kBraking || st == GateState::kHeld) {
      braking += st == GateState::kBraking ? 1 : 0;
      held += st == GateState::kHeld ? 1 : 0;
      if (first_stop < 0) {
        first_stop = k;
        pair = o.pair;
      }
    }
    if (k == 359) {
      EXPECT_EQ(st, GateState::kHeld);
    }
    if (k >= 360) {
      EXPECT_NE(st, GateState::kHeld) << "tick " << k << ": resumed";
    }
  }
  std::printf(
      "stopped at tick %d by capsules %d and %d (clearance %.3f m); braking %d, held %d "
      "ticks\n",
      first_stop, pair.first, pair.second, static_cast<double>(pair.clearance_m), braking, held);
  EXPECT_GE(first_stop, 0);
  EXPECT_EQ(pair.first, kTorso);
  EXPECT_GE(pair.second, kLeftFirst);
  EXPECT_LE(pair.second, kLeftLast);
  EXPECT_LT(pair.clearance_m, 0.02f);
  EXPECT_LE(watch.worst_acceleration(), 1.0 + kFloatTolerance);
}

// The person's head where the left hand is going: the keep-out stops the arm.
TEST(SafetyGate, TheHeadKeepOutStopsTheArm) {
  auto gate = make_gate();
  BadCase c = left_arm_into_the_torso(*gate);  // only for its clear configuration
  gate->reset(c.safe);
  float goal[kJ];
  for (int j = 0; j < kJ; ++j)
    goal[j] = c.safe[j];
  goal[0] = c.safe[0] + 0.6f;  // swing the left arm
  // Where the left hand ends up: a head placed there.
  double q[kJ];
  for (int j = 0; j < kJ; ++j)
    q[j] = goal[j];
  std::uint16_t calls = 0;
  (void)gate->check(q, &calls);
  const auto& hand = gate->placed(kLeftLast);
  float y[kO] = {};
  for (int a = 0; a < 3; ++a)
    y[a] = static_cast<float>(hand.a(a));
  gate->reset(c.safe);
  int first_stop = -1;
  bbip::fw::PairReport pair{};
  for (int k = 0; k < 240 && first_stop < 0; ++k) {
    bbip::fw::GateOutput<Shape> o;
    const GateState st = gate->step(goal, y, &o);
    if (st == GateState::kBraking || st == GateState::kHeld) {
      first_stop = k;
      pair = o.pair;
    }
  }
  ASSERT_GE(first_stop, 0);
  EXPECT_EQ(pair.second, gate->capsules());  // the keep-out sphere
  EXPECT_GE(pair.first, kLeftFirst);
  EXPECT_LE(pair.first, kLeftLast);
}

// The person's head comes to the resting left hand: the arm may not move towards it, and may
// move away (a gate that only held would keep it there).
TEST(SafetyGate, TheArmsMoveAwayFromAHeadThatCameToThem) {
  auto gate = make_gate();
  BadCase c = left_arm_into_the_torso(*gate);  // only for its clear configuration
  gate->reset(c.safe);
  double q[kJ];
  for (int j = 0; j < kJ; ++j)
    q[j] = c.safe[j];
  std::uint16_t calls = 0;
  (void)gate->check(q, &calls);
  const auto hand = gate->placed(kLeftLast);
  float y[kO] = {};
  for (int a = 0; a < 3; ++a)
    y[a] = static_cast<float>(hand.a(a) + (a == 2 ? 0.02 : 0.0));  // the head on the hand
  bbip::fw::GateOutput<Shape> o;
  // Still: allowed (it comes no closer), and the keep-out is named.
  EXPECT_EQ(gate->step(c.safe, y, &o), GateState::kEscaping);
  EXPECT_EQ(o.pair.second, gate->capsules());
  // Towards the head's side (the hand rises into it): held still.
  float into[kJ], away[kJ];
  for (int j = 0; j < kJ; ++j)
    into[j] = away[j] = c.safe[j];
  into[1] = c.safe[1] - 0.3f;  // left_s1 up
  away[1] = c.safe[1] + 0.3f;  // left_s1 down
  for (int k = 0; k < 60; ++k)
    EXPECT_EQ(gate->step(into, y, &o), GateState::kHeld) << "tick " << k;
  // Away from it: it moves, and ends clear of the keep-out.
  int escaping = 0;
  for (int k = 0; k < 240; ++k) {
    const GateState st = gate->step(away, y, &o);
    EXPECT_NE(st, GateState::kHeld) << "tick " << k;
    EXPECT_NE(st, GateState::kBraking) << "tick " << k;
    escaping += st == GateState::kEscaping ? 1 : 0;
  }
  EXPECT_GT(escaping, 0);
  EXPECT_EQ(o.state, GateState::kPassed);
  EXPECT_NEAR(o.command[1], away[1], 1e-6);
  for (int j = 0; j < kJ; ++j)
    q[j] = o.command[static_cast<std::size_t>(j)];
  gate->observe(y);
  EXPECT_LT(gate->check(q, &calls).first, 0);
}

// The same model without its safety model: the gate says so and passes the prediction on.
TEST(SafetyGate, AModelWithoutASafetyModelIsUngated) {
  auto model = bbip::host::TrainedModel::from_view(default_view());
  model.safety = {};
  const auto bytes = model.to_blob();
  bbip::blob::ModelView v;
  ASSERT_EQ(bbip::blob::verify_bytes(bytes, &v), bbip::blob::Status::kOk);
  ASSERT_FALSE(v.has_safety());
  Gate gate;
  gate.configure(v, v.tick_rate_hz);
  float pred[kJ];
  for (int j = 0; j < kJ; ++j)
    pred[j] = 10.0f + static_cast<float>(j);  // far beyond every limit
  bbip::fw::GateOutput<Shape> o;
  EXPECT_EQ(gate.step(pred, static_cast<const float*>(nullptr), &o), GateState::kUngated);
  for (int j = 0; j < kJ; ++j)
    EXPECT_EQ(o.command[static_cast<std::size_t>(j)], pred[j]);
}

// The controller's command is the gate's: over the golden switching demo every command keeps
// the limits, and the filter's prediction is unchanged by the gate (the filter never sees it).
TEST(SafetyGate, TheControllerTickSendsTheGatedCommand) {
  using Controller = bbip::fw::Controller<Shape, float>;
  const auto demo =
      bbip::host::read_csv(BBIP_SOURCE_DIR "/tests/golden/left_high_to_right_high_s01_d01.csv");
  auto c = std::make_unique<Controller>();
  ASSERT_EQ(c->init(m::kBlob, m::kBlobSize, {}), bbip::blob::Status::kOk);
  LimitWatch watch(limits(), 1.0 / 120.0);
  std::vector<int> cols;
  cols.reserve(m::Dims::kObservedNames.size());
  for (const char* n : m::Dims::kObservedNames)
    cols.push_back(demo.column(n));
  int changed = 0;
  for (Eigen::Index k = 0; k < demo.values.rows(); ++k) {
    float y[kO];
    for (int o = 0; o < kO; ++o)
      y[o] = static_cast<float>(demo.values(k, cols[static_cast<std::size_t>(o)]));
    Controller::Output out;
    c->tick(y, &out);
    watch.see(out.gate, static_cast<int>(k));
    changed += out.gate.state != GateState::kPassed ? 1 : 0;
  }
  const auto& n = c->gate().counters();
  EXPECT_EQ(n.passed + n.limited + n.braking + n.held + n.escaping,
            static_cast<std::uint32_t>(demo.values.rows()));
  EXPECT_GT(changed, 0);
  EXPECT_LE(watch.worst_speed(), 1.0 + kFloatTolerance);
  EXPECT_LE(watch.worst_acceleration(), 1.0 + kFloatTolerance);
}

// The verifier refuses a safety model that does not hold together, and names the section.
TEST(SafetyGate, TheVerifierRefusesABrokenSafetyModel) {
  const auto good = bbip::host::TrainedModel::from_view(default_view());
  auto expect = [&](const char* what, auto edit, bbip::blob::Status want, std::uint32_t tag) {
    auto model = good;
    edit(model.safety);
    const auto bytes = model.to_blob();
    bbip::blob::ModelView v;
    bbip::blob::Diagnostic diag;
    EXPECT_EQ(bbip::blob::verify_bytes(bytes, &v, &diag), want) << what;
    EXPECT_EQ(diag.tag, tag) << what;
  };
  using St = bbip::blob::Status;
  namespace t = bbip::blob::tag;
  const auto joint = [](int j, int col) {
    return static_cast<std::size_t>(j) * s::kJointColumns + static_cast<std::size_t>(col);
  };
  const auto capsule = [](int i, int col) {
    return static_cast<std::size_t>(i) * s::kCapsuleColumns + static_cast<std::size_t>(col);
  };
  expect(
      "chains out of order", [&](bbip::host::SafetyModel& m) { m.joints[joint(3, 0)] = 1; },
      St::kInvalidValue, t::kRobotJoints);
  expect(
      "a rotation that is not one",
      [&](bbip::host::SafetyModel& m) { m.joints[joint(2, s::kJointRotation)] += 0.1f; },
      St::kInvalidValue, t::kRobotJoints);
  expect(
      "limits crossed",
      [&](bbip::host::SafetyModel& m) { m.joints[joint(5, s::kJointLower)] = 4.0f; },
      St::kInvalidValue, t::kRobotJoints);
  expect(
      "no acceleration limit",
      [&](bbip::host::SafetyModel& m) { m.joints[joint(5, s::kJointAcceleration)] = 0.0f; },
      St::kInvalidValue, t::kRobotJoints);
  expect(
      "a capsule on a link that does not exist",
      [&](bbip::host::SafetyModel& m) { m.capsules[capsule(4, s::kCapsuleLink)] = 8.0f; },
      St::kInvalidValue, t::kCapsules);
  expect(
      "a negative radius",
      [&](bbip::host::SafetyModel& m) { m.capsules[capsule(4, s::kCapsuleRadius)] = -0.1f; },
      St::kInvalidValue, t::kCapsules);
  expect(
      "a pair beyond the capsules", [&](bbip::host::SafetyModel& m) { m.pairs[1] = 24; },
      St::kInvalidValue, t::kCollisionPairs);
  expect(
      "a pair in the wrong order",
      [&](bbip::host::SafetyModel& m) { std::swap(m.pairs[0], m.pairs[1]); }, St::kInvalidValue,
      t::kCollisionPairs);
  expect(
      "a keep-out centre that is not observed",
      [&](bbip::host::SafetyModel& m) { m.keepout[2] = 9; }, St::kInvalidValue, t::kKeepout);
  expect(
      "a keep-out pair without a keep-out", [&](bbip::host::SafetyModel& m) { m.keepout.clear(); },
      St::kInvalidValue, t::kCollisionPairs);
  expect(
      "GJK with no iterations",
      [&](bbip::host::SafetyModel& m) { m.params[s::kGjkIterations] = 0.0f; }, St::kInvalidValue,
      t::kSafetyParams);
  expect(
      "a NaN limit",
      [&](bbip::host::SafetyModel& m) { m.joints[joint(0, s::kJointUpper)] = std::nanf(""); },
      St::kNonFiniteValue, t::kRobotJoints);
}

}  // namespace
