// The safety gate (docs/safety.md): the last stage of the controller tick. Every command the
// firmware emits is the gate's, never the filter's prediction directly:
//   1. the prediction clamped to the joint position limits is the target;
//   2. each joint moves towards it within its velocity and acceleration limits, along a smooth
//      approach: it follows the target's velocity and closes the error at the speed from which it
//      can still stop on the target, never faster towards a position limit than it can stop
//      before it, and never changes its velocity by more than the acceleration limit allows;
//   3. the forward kinematics of that candidate, and of the point where the arms would come to
//      rest if they braked from it at full deceleration, place the robot's capsules; every pair of
//      the model's list (arm against arm, arm against torso, head and pedestal, arm against the
//      keep-out sphere around the person's head) must keep the margin, decided by libccd's GJK
//      (collision.hpp). A check that does not converge counts as a collision;
//   4. if both are clear, the candidate goes out. If not, the arms brake along their last path
//      at full deceleration (its rest point was checked clear on the tick it was accepted) and
//      come to a hold; the state and the offending pair are reported; once a candidate is clear
//      again they accelerate from rest, so resuming is smooth too. Where the arms already are
//      within a margin (a start there, or the person's head came to them), a candidate may keep
//      such a pair within it as long as it comes no closer, so the arms can move away.
// The safety model comes from the blob (format 1.3: ROBO, CAPS, CPAI, SAFE, KEEP). No heap, no
// exceptions; the work per tick is bounded by 3 x (forward kinematics of Dc joints + the model's
// pairs x (a bounding-sphere test + at most one GJK of SAFE's iteration bound)): the candidate,
// its rest point, and after a stop the configuration the arms are in.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "bbip/blob/format.hpp"
#include "bbip/blob/verify.hpp"
#include "bbip/detmath.hpp"
#include "bbip/fw/collision.hpp"
#include "bbip/fw/kinematics.hpp"

namespace bbip::fw {

enum class GateState : std::uint8_t {
  kPassed = 0,    // the command is the prediction
  kLimited = 1,   // position, velocity or acceleration limits changed it; every pair clear
  kBraking = 2,   // a pair would come within the margin: decelerating at the limits
  kHeld = 3,      // at rest after braking, the candidate still not clear
  kUngated = 4,   // the model has no safety model: the prediction goes out unchecked (the board
                  // application refuses such a model; the host replays it for toy models)
  kEscaping = 5,  // a pair is within its margin where the arms are (a start there, or the head
                  // came to them): the command moves, limited, and that pair comes no closer
};

const char* gate_state_name(GateState s);

// What the gate found in one configuration check.
struct PairReport {
  float clearance_m = 0.0f;  // closed-form surface distance of that pair (negative: overlap)
  std::int16_t first = -1;   // capsule indices of the offending pair (-1: none); the second is
  std::int16_t second = -1;  // the capsule count for the keep-out sphere
};

// One tick's gate output. No padding (the layout is all 4-, 2- and 1-byte fields in order), so
// two outputs compare bit for bit with memcmp.
template <typename Shape>
struct GateOutput {
  std::array<float, static_cast<std::size_t>(Shape::kMaxControlled)> command{};   // rad
  std::array<float, static_cast<std::size_t>(Shape::kMaxControlled)> velocity{};  // rad/s
  PairReport pair{};            // when braking or held: the pair that stopped the arms
  std::uint16_t gjk_calls = 0;  // GJK runs this tick (the bounding spheres settle the rest)
  GateState state = GateState::kUngated;
  PairCheck pair_check = PairCheck::kClear;  // kNotConverged: GJK ran out of iterations
  std::uint8_t keepout_known = 0;            // 1: a head position has been seen
  std::uint8_t reserved[3] = {0, 0, 0};
};

// Counts of gate states since init.
struct GateCounters {
  std::uint32_t passed = 0, limited = 0, braking = 0, held = 0, ungated = 0, escaping = 0;
  std::uint32_t not_converged = 0;  // checks that ran out of iterations (counted as collisions)

  // The counts since `b` (an earlier copy of these counters).
  GateCounters since(const GateCounters& b) const {
    return {passed - b.passed,
            limited - b.limited,
            braking - b.braking,
            held - b.held,
            ungated - b.ungated,
            escaping - b.escaping,
            not_converged - b.not_converged};
  }
};

template <typename Shape>
class SafetyGate {
  static constexpr int kMaxJoints = Shape::kMaxControlled > 0 ? Shape::kMaxControlled : 1;
  static constexpr int kMaxCapsules = static_cast<int>(blob::safety::kMaxCapsules);
  static constexpr int kMaxPairs = static_cast<int>(blob::safety::kMaxPairs);
  // A command within this of the prediction counts as unchanged (rad).
  static constexpr double kUnchanged = 1e-6;

 public:
  // Reads the safety model from a verified view (its values were checked by the verifier).
  // `tick_rate_hz` is the model's tick. Without a safety model the gate passes predictions
  // through as kUngated.
  void configure(const blob::ModelView& v, float tick_rate_hz) {
    enabled_ = false;
    capsules_ = 0;
    pairs_ = 0;
    has_keepout_ = false;
    have_state_ = false;
    have_target_ = false;
    at_clear_ = false;
    head_known_ = false;
    counters_ = GateCounters{};
    dt_ = 1.0 / static_cast<double>(tick_rate_hz);
    joints_ = static_cast<int>(v.dims.controlled);
    if (!v.has_safety()) return;
    namespace s = blob::safety;
    enabled_ = true;
    const auto& J = v.robot_joints;
    int chain = -1;
    for (int j = 0; j < joints_; ++j) {
      const auto r = static_cast<std::uint32_t>(j);
      const int c = static_cast<int>(J(r, s::kJointChain));
      if (c != chain) chain_start_[c] = j;
      chain = c;
      first_in_chain_[j] = chain_start_[c] == j;
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b)
          origin_[j].R(a, b) = J(r, static_cast<std::uint32_t>(s::kJointRotation + 3 * a + b));
        origin_[j].p(a) = J(r, static_cast<std::uint32_t>(s::kJointPosition + a));
        axis_[j](a) = J(r, static_cast<std::uint32_t>(s::kJointAxis + a));
      }
      lower_[j] = J(r, s::kJointLower);
      upper_[j] = J(r, s::kJointUpper);
      vmax_[j] = J(r, s::kJointVelocity);
      amax_[j] = J(r, s::kJointAcceleration);
    }
    const auto& C = v.capsules;
    capsules_ = static_cast<int>(C.rows());
    for (int i = 0; i < capsules_; ++i) {
      const auto r = static_cast<std::uint32_t>(i);
      const int c = static_cast<int>(C(r, s::kCapsuleChain));
      const int link = static_cast<int>(C(r, s::kCapsuleLink));
      frame_of_[i] = link == 0 ? -1 : chain_start_[c] + link - 1;  // -1: the root
      for (int a = 0; a < 3; ++a) {
        local_a_[i](a) = C(r, static_cast<std::uint32_t>(s::kCapsuleA + a));
        local_b_[i](a) = C(r, static_cast<std::uint32_t>(s::kCapsuleB + a));
      }
      radius_[i] = C(r, s::kCapsuleRadius);
    }
    pairs_ = static_cast<int>(v.collision_pairs.rows());
    for (int p = 0; p < pairs_; ++p) {
      pair_[p][0] = static_cast<std::int16_t>(v.collision_pairs(static_cast<std::uint32_t>(p), 0));
      pair_[p][1] = static_cast<std::int16_t>(v.collision_pairs(static_cast<std::uint32_t>(p), 1));
    }
    margin_ = v.safety_params[s::kMargin];
    keepout_radius_ = v.safety_params[s::kKeepoutRadius];
    iterations_ = static_cast<std::uint32_t>(v.safety_params[s::kGjkIterations]);
    has_keepout_ = !v.keepout_dofs.empty();
    for (int a = 0; a < 3 && has_keepout_; ++a)
      keepout_dof_[a] = static_cast<int>(v.keepout_dofs[static_cast<std::uint32_t>(a)]);
  }

  bool enabled() const { return enabled_; }
  int capsules() const { return capsules_; }
  int pairs() const { return pairs_; }

  // Forgets the commanded state: the next step starts at rest, from `q_actual` (the drives'
  // positions; null: from the next prediction, clamped to the limits).
  void reset(const float* q_actual = nullptr) {
    have_state_ = false;
    have_target_ = false;
    at_clear_ = false;
    if (q_actual != nullptr) {
      for (int j = 0; j < joints_; ++j) {
        q_[j] = clamp(static_cast<double>(q_actual[j]), lower_[j], upper_[j]);
        v_[j] = 0.0;
      }
      have_state_ = true;
    }
    head_known_ = false;
  }

  // The keep-out sphere's centre from a usable observation (null: it stays where it was).
  template <typename Scalar>
  void observe(const Scalar* observation) {
    if (observation == nullptr || !has_keepout_) return;
    Vec3<double> h;
    for (int a = 0; a < 3; ++a)
      h(a) = static_cast<double>(observation[keepout_dof_[a]]);
    if (!(finite(h(0)) && finite(h(1)) && finite(h(2)))) return;
    head_ = h;
    head_known_ = true;
  }

  // One tick: `prediction` (Dc values), `observation` (the tick's usable observation, or null:
  // the keep-out stays where the head was last seen). Returns the state; *out gets the command.
  // Not inlined, so that callgrind counts it alone (docs/safety.md, "Cost").
  template <typename Scalar>
  [[gnu::noinline]] GateState step(const Scalar* prediction, const Scalar* observation,
                                   GateOutput<Shape>* out) {
    GateOutput<Shape> o{};
    if (!enabled_) {
      for (int j = 0; j < joints_; ++j)
        o.command[static_cast<std::size_t>(j)] = static_cast<float>(prediction[j]);
      o.state = GateState::kUngated;
      ++counters_.ungated;
      *out = o;
      return o.state;
    }
    observe(observation);
    bool prediction_ok = true;
    for (int j = 0; j < joints_; ++j)
      prediction_ok = prediction_ok && finite(static_cast<double>(prediction[j]));
    if (!have_state_) {
      // At rest where the first prediction is (the replay), or where reset() put the drives.
      for (int j = 0; j < joints_; ++j) {
        q_[j] =
            clamp(prediction_ok ? static_cast<double>(prediction[j]) : 0.0, lower_[j], upper_[j]);
        v_[j] = 0.0;
      }
      have_state_ = true;
    }
    // 1-2. The target within the position limits, approached within the velocity and
    // acceleration limits.
    double qn[kMaxJoints], vn[kMaxJoints], qs[kMaxJoints];
    bool changed = !prediction_ok;
    for (int j = 0; j < joints_; ++j) {
      const double want = prediction_ok ? static_cast<double>(prediction[j]) : q_[j];
      const double target = clamp(want, lower_[j], upper_[j]);
      // The target's own velocity (from the last tick's target) is followed, and the error
      // closed at the speed from which the joint can still stop on the target.
      // A jump faster than the joint may move is not a velocity to follow.
      double vt = have_target_ ? (target - target_[j]) / dt_ : 0.0;
      vt = vt <= vmax_[j] && vt >= -vmax_[j] ? vt : 0.0;
      target_[j] = target;
      const double e = target - q_[j];
      const double ae = e < 0.0 ? -e : e;
      double speed = stopping_speed(ae, amax_[j]);
      speed = speed < ae / dt_ ? speed : ae / dt_;  // no overshoot within one tick
      double vdes = vt + (e < 0.0 ? -speed : speed);
      // Never faster towards a position limit than it can stop before it.
      const double up = stopping_speed(upper_[j] - q_[j], amax_[j]);
      const double down = -stopping_speed(q_[j] - lower_[j], amax_[j]);
      vdes = clamp(vdes, down > -vmax_[j] ? down : -vmax_[j], up < vmax_[j] ? up : vmax_[j]);
      const double dv = amax_[j] * dt_;
      double v = clamp(vdes, v_[j] - dv, v_[j] + dv);
      double q = q_[j] + v * dt_;
      if (q < lower_[j] || q > upper_[j]) {
        q = clamp(q, lower_[j], upper_[j]);
        v = (q - q_[j]) / dt_;
      }
      qn[j] = q;
      vn[j] = v;
      // Where this joint comes to rest braking at its limit from here (the ticks after this).
      const double decel = v > 0.0 ? v - amax_[j] * dt_ : v + amax_[j] * dt_;
      const bool stops = v > 0.0 ? decel <= 0.0 : decel >= 0.0;
      const double stop = stops ? 0.0 : (v < 0.0 ? -1.0 : 1.0) * braking_distance(decel, amax_[j]);
      qs[j] = clamp(q + stop, lower_[j], upper_[j]);
      const double off = q - want;
      changed = changed || off > kUnchanged || off < -kUnchanged;
    }
    have_target_ = true;
    // 3. The candidate and its rest point, checked. Where the arms already are within a margin
    // (at the start, after a stop, or the head came to them), a pair that is may stay so if it
    // comes no closer: the arms can always move away.
    std::uint16_t calls = 0;
    escapes_ = 0;
    if (!at_clear_) find_escapes(&calls);
    within_ = false;
    PairReport bad = check_pairs(qn, &calls, true);
    if (bad.first < 0) bad = check_pairs(qs, &calls, true);
    o.gjk_calls = calls;
    o.keepout_known = head_known_ ? 1 : 0;
    if (bad.first < 0) {
      for (int j = 0; j < joints_; ++j) {
        q_[j] = qn[j];
        v_[j] = vn[j];
      }
      o.state =
          within_ ? GateState::kEscaping : (changed ? GateState::kLimited : GateState::kPassed);
      if (within_) o.pair = escaped_;
      at_clear_ = !within_;
    } else {
      // 4. Brake along the last path: its rest point was checked on the tick it was accepted.
      bool moving = false;
      for (int j = 0; j < joints_; ++j) {
        const double dv = amax_[j] * dt_;
        const double v = v_[j] > dv ? v_[j] - dv : (v_[j] < -dv ? v_[j] + dv : 0.0);
        q_[j] = clamp(q_[j] + v * dt_, lower_[j], upper_[j]);
        v_[j] = v;
        moving = moving || v != 0.0;
      }
      o.state = moving ? GateState::kBraking : GateState::kHeld;
      at_clear_ = false;
      o.pair = bad;
      o.pair_check = check_;
      counters_.not_converged += check_ == PairCheck::kNotConverged ? 1u : 0u;
    }
    for (int j = 0; j < joints_; ++j) {
      o.command[static_cast<std::size_t>(j)] = static_cast<float>(q_[j]);
      o.velocity[static_cast<std::size_t>(j)] = static_cast<float>(v_[j]);
    }
    count(o.state);
    *out = o;
    return o.state;
  }

  // Where each joint comes to rest braking at its acceleration limit from the commanded state
  // (the current command at rest, before the first step): a hold's target. Dc values.
  void rest_point(float* q_rest) const {
    for (int j = 0; j < joints_; ++j) {
      const double v = have_state_ ? v_[j] : 0.0;
      const double stop = v == 0.0 ? 0.0 : (v < 0.0 ? -1.0 : 1.0) * braking_distance(v, amax_[j]);
      q_rest[j] = static_cast<float>(have_state_ ? clamp(q_[j] + stop, lower_[j], upper_[j]) : 0.0);
    }
  }
  // Joint j's drive did not get the last command (its frame was refused): it holds `q`, at rest,
  // and the next step starts from there. `q` is a command this gate let out before.
  void drive_held(int j, float q) {
    if (j < 0 || j >= joints_ || !have_state_) return;
    q_[j] = clamp(static_cast<double>(q), lower_[j], upper_[j]);
    v_[j] = 0.0;
  }
  // The next step follows no target velocity (a new target that is not the last one moved on:
  // a hold's fixed rest point).
  void forget_target() { have_target_ = false; }
  bool has_state() const { return have_state_; }

  // The first pair of the model's list that comes within the margin at joint angles `q` (none:
  // first = -1): bounding spheres first, GJK for the rest (check_pair).
  PairReport check(const double* q, std::uint16_t* gjk_calls) {
    return check_pairs(q, gjk_calls, false);
  }

  // The capsules placed at joint angles `q` (index capsules() is the keep-out sphere).
  const PlacedCapsule& placed(int i) const { return placed_[i]; }
  const GateCounters& counters() const { return counters_; }

 private:
  static double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }
  // Braking by a * dt per tick (the velocity updated first, then the position by it) from speed
  // v = a dt x covers a dt^2 ((n + 1) x - n (n + 1) / 2) with n = floor(x), the move of this tick
  // included. stopping_speed() is the fastest speed that stops within `distance`;
  // braking_distance() the distance from `speed`. Both exact in that model, so no joint overshoots
  // a position limit or a target it brakes for.
  double stopping_speed(double distance, double a) const {
    if (!(distance > 0.0)) return 0.0;
    const double adt = a * dt_;
    const double d = distance / (adt * dt_);
    const double n = std::floor((detmath::sqrt(1.0 + 8.0 * d) - 1.0) * 0.5);
    return adt * (d + 0.5 * n * (n + 1.0)) / (n + 1.0);
  }
  double braking_distance(double speed, double a) const {
    const double adt = a * dt_;
    const double x = (speed < 0.0 ? -speed : speed) / adt;
    const double n = std::floor(x);
    return adt * dt_ * ((n + 1.0) * x - 0.5 * n * (n + 1.0));
  }
  static bool finite(double v) { return v == v && v - v == 0.0; }

  // The first pair within its margin at `q`, in the model's order; with `escapes`, a pair found
  // within it where the arms are now (find_escapes) is passed over if it comes no closer.
  PairReport check_pairs(const double* q, std::uint16_t* gjk_calls, bool escapes) {
    place(q);
    PairReport r{};
    check_ = PairCheck::kClear;
    for (int p = 0; p < pairs_; ++p) {
      double clearance = 0.0;
      const PairCheck c = check_pair(p, gjk_calls, &clearance);
      if (c == PairCheck::kClear) continue;
      const int i = pair_[p][0];
      const int k = pair_[p][1];
      if (escapes && c == PairCheck::kCollision) {
        bool allowed = false;
        for (int e = 0; e < escapes_ && !allowed; ++e)
          allowed = escape_pair_[e] == p && clearance >= escape_clearance_[e];
        if (allowed) {
          if (!within_) {
            escaped_.first = static_cast<std::int16_t>(i);
            escaped_.second = static_cast<std::int16_t>(k);
            escaped_.clearance_m = static_cast<float>(clearance);
          }
          within_ = true;
          continue;
        }
      }
      r.first = static_cast<std::int16_t>(i);
      r.second = static_cast<std::int16_t>(k);
      check_ = c;
      r.clearance_m = static_cast<float>(clearance);
      return r;
    }
    return r;
  }

  // Pair p of the placed capsules: clear when their enclosing spheres, inflated by the margin,
  // are apart (and a keep-out pair before any head was seen); else libccd's decision, with the
  // closed-form clearance in *clearance when it is not clear.
  PairCheck check_pair(int p, std::uint16_t* gjk_calls, double* clearance) {
    const int i = pair_[p][0];
    const int k = pair_[p][1];
    if (k == capsules_ && !head_known_) return PairCheck::kClear;
    const double reach = bound_[i] + bound_[k] + margin_;
    if ((centre_[i] - centre_[k]).squaredNorm() > reach * reach) return PairCheck::kClear;
    const PlacedCapsule& a = placed_[i];
    const PlacedCapsule& b = placed_[k];
    ++*gjk_calls;
    const PairCheck c = check_capsules(a, b, margin_, iterations_);
    if (c != PairCheck::kClear) {
      *clearance = capsule_clearance(a.a, a.b, a.radius, b.a, b.b, b.radius);
    }
    return c;
  }

  // Every pair within its margin where the arms are now, with its clearance.
  void find_escapes(std::uint16_t* gjk_calls) {
    place(q_);
    for (int p = 0; p < pairs_; ++p) {
      double clearance = 0.0;
      if (check_pair(p, gjk_calls, &clearance) != PairCheck::kCollision) continue;
      escape_pair_[escapes_] = static_cast<std::int16_t>(p);
      escape_clearance_[escapes_] = clearance;
      ++escapes_;
    }
  }

  void place(const double* q) {
    for (int j = 0; j < joints_; ++j) {
      const Pose<double> parent = first_in_chain_[j] ? Pose<double>{} : frames_[j - 1];
      frames_[j] = joint_child_frame(parent, origin_[j], axis_[j], q[j]);
    }
    for (int i = 0; i < capsules_; ++i) {
      PlacedCapsule& c = placed_[i];
      if (frame_of_[i] < 0) {
        c.a = local_a_[i];
        c.b = local_b_[i];
      } else {
        c.a = frames_[frame_of_[i]].apply(local_a_[i]);
        c.b = frames_[frame_of_[i]].apply(local_b_[i]);
      }
      c.radius = radius_[i];
      centre_[i] = 0.5 * (c.a + c.b);
      bound_[i] = 0.5 * (c.b - c.a).norm() + c.radius;
    }
    PlacedCapsule& h = placed_[capsules_];
    h.a = head_;
    h.b = head_;
    h.radius = keepout_radius_;
    centre_[capsules_] = head_;
    bound_[capsules_] = keepout_radius_;
  }

  void count(GateState s) {
    counters_.passed += s == GateState::kPassed ? 1u : 0u;
    counters_.limited += s == GateState::kLimited ? 1u : 0u;
    counters_.braking += s == GateState::kBraking ? 1u : 0u;
    counters_.held += s == GateState::kHeld ? 1u : 0u;
    counters_.escaping += s == GateState::kEscaping ? 1u : 0u;
  }

  bool enabled_ = false;
  int joints_ = 0, capsules_ = 0, pairs_ = 0;
  double dt_ = 1.0 / 120.0;
  // The chains: joint j's origin, axis and limits; whether it is the first of its chain.
  Pose<double> origin_[kMaxJoints] = {};
  Vec3<double> axis_[kMaxJoints] = {};
  double lower_[kMaxJoints] = {}, upper_[kMaxJoints] = {}, vmax_[kMaxJoints] = {},
         amax_[kMaxJoints] = {};
  bool first_in_chain_[kMaxJoints] = {};
  int chain_start_[blob::safety::kMaxChains] = {};
  // The capsules in their link frames, and the frame each hangs on (-1: the root).
  Vec3<double> local_a_[kMaxCapsules] = {}, local_b_[kMaxCapsules] = {};
  double radius_[kMaxCapsules] = {};
  int frame_of_[kMaxCapsules] = {};
  std::int16_t pair_[kMaxPairs][2] = {};
  double margin_ = 0.0, keepout_radius_ = 0.0;
  std::uint32_t iterations_ = 1;
  bool has_keepout_ = false;
  int keepout_dof_[3] = {0, 0, 0};
  // Per tick: the commanded state, the head, the link frames and the placed capsules.
  bool have_state_ = false, head_known_ = false;
  double q_[kMaxJoints] = {}, v_[kMaxJoints] = {};
  bool have_target_ = false;
  double target_[kMaxJoints] = {};  // the last tick's target
  Vec3<double> head_ = Vec3<double>::Zero();
  Pose<double> frames_[kMaxJoints] = {};
  PlacedCapsule placed_[kMaxCapsules + 1] = {};
  Vec3<double> centre_[kMaxCapsules + 1] = {};
  double bound_[kMaxCapsules + 1] = {};
  PairCheck check_ = PairCheck::kClear;  // the last check's verdict on its offending pair
  // Whether the arms' commanded configuration was accepted with every pair clear (else the next
  // step looks for the pairs it may move away from: escape_pair_, their clearance then).
  bool at_clear_ = false, within_ = false;
  PairReport escaped_{};  // the first pair allowed to stay within its margin this step
  int escapes_ = 0;
  std::int16_t escape_pair_[kMaxPairs] = {};
  double escape_clearance_[kMaxPairs] = {};
  GateCounters counters_{};
};

inline const char* gate_state_name(GateState s) {
  switch (s) {
    case GateState::kPassed:
      return "passed";
    case GateState::kLimited:
      return "limited";
    case GateState::kBraking:
      return "braking";
    case GateState::kHeld:
      return "held";
    case GateState::kUngated:
      return "ungated";
    case GateState::kEscaping:
      return "escaping";
  }
  return "unknown";
}

}  // namespace bbip::fw
