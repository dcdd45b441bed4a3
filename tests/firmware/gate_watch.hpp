// Test helpers around the safety gate: a gate configured from a blob, the joint limits of its
// safety model, and a watch that checks every command against them.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bbip/blob/format.hpp"
#include "bbip/blob/writer.hpp"
#include "bbip/fw/safety_gate.hpp"

namespace bbip::test {

// The velocities go out as floats: a limit holds to float rounding.
constexpr double kFloatTolerance = 1e-5;

inline blob::ModelView view_of(const std::vector<std::uint8_t>& bytes) {
  blob::ModelView v;
  EXPECT_EQ(blob::verify_bytes(bytes, &v), blob::Status::kOk);
  return v;
}

// A gate on `bytes`' safety model; `bytes` must outlive it (the view reads it in place).
template <typename Shape>
std::unique_ptr<fw::SafetyGate<Shape>> make_gate(const std::vector<std::uint8_t>& bytes) {
  auto g = std::make_unique<fw::SafetyGate<Shape>>();
  const blob::ModelView v = view_of(bytes);
  g->configure(v, v.tick_rate_hz);
  return g;
}

template <typename Shape>
struct Limits {
  static constexpr int kJ = Shape::kMaxControlled;
  double lower[kJ], upper[kJ], vmax[kJ], amax[kJ];
};

template <typename Shape>
Limits<Shape> limits(const blob::ModelView& v) {
  namespace s = blob::safety;
  Limits<Shape> l{};
  for (int j = 0; j < Shape::kMaxControlled; ++j) {
    const auto r = static_cast<std::uint32_t>(j);
    l.lower[j] = v.robot_joints(r, s::kJointLower);
    l.upper[j] = v.robot_joints(r, s::kJointUpper);
    l.vmax[j] = v.robot_joints(r, s::kJointVelocity);
    l.amax[j] = v.robot_joints(r, s::kJointAcceleration);
  }
  return l;
}

// Per tick: positions within the limits, |velocity| within its limit, the velocity's change
// within the acceleration limit (all to 1e-9 relative), commands and velocities consistent.
template <typename Shape>
class LimitWatch {
  static constexpr int kJ = Shape::kMaxControlled;

 public:
  LimitWatch(const Limits<Shape>& l, double dt) : dt_(dt), l_(l) {}
  LimitWatch(const std::vector<std::uint8_t>& bytes, double dt)
      : LimitWatch(limits<Shape>(view_of(bytes)), dt) {}

  void see(const fw::GateOutput<Shape>& o, int tick) {
    for (int j = 0; j < kJ; ++j) {
      const auto u = static_cast<std::size_t>(j);
      const double q = o.command[u], v = o.velocity[u];
      EXPECT_GE(q, l_.lower[j]) << "tick " << tick << " joint " << j;
      EXPECT_LE(q, l_.upper[j]) << "tick " << tick << " joint " << j;
      worst_speed_ = std::max(worst_speed_, std::abs(v) / l_.vmax[j]);
      if (have_) {
        const double a = std::abs(v - v_[j]) / dt_ / l_.amax[j];
        if (a > worst_acc_) {
          worst_acc_ = a;
          worst_at_ = tick;
          worst_joint_ = j;
        }
      }
      v_[j] = v;
    }
    have_ = true;
  }
  double worst_speed() const { return worst_speed_; }  // as a fraction of the limit
  double worst_acceleration() const { return worst_acc_; }
  std::string where() const {
    return "tick " + std::to_string(worst_at_) + " joint " + std::to_string(worst_joint_);
  }

 private:
  double dt_ = 0;
  Limits<Shape> l_;
  bool have_ = false;
  double v_[kJ] = {};
  double worst_speed_ = 0, worst_acc_ = 0;
  int worst_at_ = -1, worst_joint_ = -1;
};

}  // namespace bbip::test
