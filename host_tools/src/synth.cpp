#include "bbip/host/synth.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "bbip/blob/file_output.hpp"
#include "bbip/fw/collision.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/host/random.hpp"

namespace bbip::host {

// What a population of people, and the robot that hugs them, draw from (docs/dataset.md: the home
// model and the held-out people, side by side).
struct PopulationModel {
  struct Range {
    double lo, hi;
  };
  Range height, distance;                // m; distance: chest front, along x
  double y_sd;                           // lateral offset, m
  double shoulder_k, shoulder_pm;        // shoulder half-width = k * height * (1 +- pm)
  double arm_k, arm_pm;                  // arm length (shoulder to wrist), likewise
  Range lag;                             // reaction lag behind the robot, s
  double lag_demo_sd;                    // per demo
  Range gamma;                           // progress warp: <1 eager, >1 hesitant
  Range lean, head_side;                 // m
  double habit_y_sd, habit_z_sd;         // per hand and placement, m
  double perception_width;               // of the robot arm's level (placement_weights)
  double commit_omega;                   // rad/s, the hand's commitment dynamics
  Range sway;                            // motion-capture sway amplitude, m
  double noise_sd;                       // motion-capture white noise, m
  Range duration, start, length, kappa;  // robot timing (start, length: of the duration)
  Range amplitude;                       // per arm
  double ready_sd, joint_sd;             // rad, on the ready pose and on open and wrap
  Range switch_start;                    // of the motion
  Range blend;                           // s
  const char* pool;                      // stream names: the people of the class demos,
  const char* switching_pool;            //   of the switching demos
  const char* stream_prefix;             //   and of each demo
};

namespace {

using Range = PopulationModel::Range;

using Q7 = Eigen::Matrix<double, 7, 1>;
using V3 = fw::Vec3<double>;
constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// Seeded streams. Each demo gets its own stream, seeded from a hash of (seed, stream name,
// person, demo, attempt), so demos do not depend on how many others are generated.
std::uint64_t stream_seed(std::uint64_t seed, const std::string& name, std::uint64_t a,
                          std::uint64_t b, std::uint64_t c) {
  using fw::splitmix64;
  return splitmix64(splitmix64(splitmix64(splitmix64(seed) ^ name_hash(name)) ^ a) ^ (b << 20 ^ c));
}

double minjerk(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

// ---------------------------------------------------------------------------------------------
// Robot key poses, left arm (Baxter joint order s0 s1 e0 e1 w0 w1 w2). Found by IK on the
// default robot for these end-effector targets in the base frame (x forward, y left, z up):
//   ready        (0.42, 0.55, 0.12)   arms slightly open in front: the hug starts here
//   open  high/mid/low  (0.35, 0.80, 0.55) / (0.40, 0.85, 0.30) / (0.40, 0.80, 0.05)
//   wrap  high/mid/low  (0.78, 0.06, 0.50) / (0.80, 0.11, 0.28) / (0.80, 0.12, 0.05)
// "wrap" puts the hand behind a person standing ~0.5 m in front of the robot. The right arm is
// the mirror image (s0, e0, w0, w2 change sign). w2 (hand roll) does not move the end effector;
// it is part of the response all the same.
enum Level { kHigh = 0, kMid = 1, kLow = 2 };
const Q7 kReady = (Q7() << -0.032, -0.564, -0.067, 1.357, -0.004, 1.749, 0.0).finished();
const Q7 kOpen[3] = {
    (Q7() << 0.110, -1.212, 0.222, 0.965, 0.057, 1.866, 0.25).finished(),
    (Q7() << 0.124, -0.808, 0.162, 0.983, 0.056, 1.627, 0.20).finished(),
    (Q7() << 0.123, -0.427, 0.102, 0.995, 0.041, 1.426, 0.15).finished(),
};
const Q7 kWrap[3] = {
    (Q7() << -0.568, -0.930, -0.589, 0.853, -0.236, 1.488, -0.50).finished(),
    (Q7() << -0.594, -0.657, -0.437, 0.903, -0.223, 1.408, -0.30).finished(),
    (Q7() << -0.599, -0.305, -0.407, 0.864, -0.182, 1.146, -0.10).finished(),
};
const Q7 kMirror = (Q7() << -1, 1, -1, 1, -1, 1, -1).finished();
// (left arm level, right arm level) per class: in left_high the robot's left hand and the
// person's left hand are raised, and the person's left hand goes over the robot's right shoulder.
const Level kClassLevels[3][2] = {{kHigh, kLow}, {kMid, kMid}, {kLow, kHigh}};

constexpr double kLimitMargin = 0.05;  // rad kept from every joint limit

// A quadratic Bezier in joint space: rest -> (via near `open`) -> wrap. It stays inside the
// convex hull of its three control points, so control points inside the limits keep the whole
// path inside them.
struct ArmPath {
  Q7 rest, via, wrap;
  Q7 at(double s) const {
    const double u = 1.0 - s;
    return (u * u) * rest + (2.0 * s * u) * via + (s * s) * wrap;
  }
};

struct RobotPlan {
  ArmPath path[2][2];  // [from/to][left/right]
  double t0 = 0, tm = 1, kappa = 1;
  bool switching = false;
  double switch_t = 0, switch_duration = 1;  // the blend, in seconds

  double sigma(double t) const { return std::pow(minjerk((t - t0) / tm), kappa); }
  double beta(double t) const {
    return switching ? minjerk((t - switch_t) / switch_duration) : 0.0;
  }
  void q(double t, Q7& left, Q7& right) const {
    const double s = sigma(t);
    const double b = beta(t);
    left = (1.0 - b) * path[0][0].at(s) + b * path[1][0].at(s);
    right = (1.0 - b) * path[0][1].at(s) + b * path[1][1].at(s);
  }
};

Q7 clamp_to_limits(const Q7& q, const fw::ArmChain<double, 7>& chain) {
  Q7 out;
  for (int j = 0; j < 7; ++j) {
    const auto& l = chain.limit[static_cast<std::size_t>(j)];
    out(j) = std::clamp(q(j), l.lower + kLimitMargin, l.upper - kLimitMargin);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// The person. Robot base frame; the person stands in front (+x) facing the robot, so the
// person's left is the robot's right (-y).
// Where a hand ends up in a hug. The person does not copy the robot's arm height; they see
// whether its arm is high, level or low and choose a placement on the robot's body: under its
// arm round the waist, round its back below its arms, or over its shoulder.
enum Placement { kUnder = 0, kAround = 1, kOver = 2 };
constexpr int kPlacements = 3;

struct Person {
  double height, distance, y_offset, arm_length, shoulder_half, lag, gamma, lean;
  double head_side;
  // The person's own habit per hand and placement (how high over the shoulder, how far round
  // the back): [hand][placement], hand 0 = the person's left.
  double style_y[2][kPlacements], style_z[2][kPlacements];
};
constexpr double kFloorZ = -0.93;  // floor in the robot base frame (base on a pedestal)

// clang-format off
constexpr PopulationModel kHome = {
    .height = {1.55, 1.90}, .distance = {0.48, 0.62}, .y_sd = 0.03,
    .shoulder_k = 0.112, .shoulder_pm = 0.05, .arm_k = 0.335, .arm_pm = 0.04,
    .lag = {0.10, 0.30}, .lag_demo_sd = 0.03, .gamma = {0.8, 1.25},
    .lean = {0.06, 0.16}, .head_side = {0.04, 0.10}, .habit_y_sd = 0.02, .habit_z_sd = 0.04,
    .perception_width = 0.10, .commit_omega = 8.0,
    .sway = {0.002, 0.006}, .noise_sd = 0.001,
    .duration = {2.0, 5.0}, .start = {0.0, 0.06}, .length = {0.72, 0.85}, .kappa = {0.85, 1.15},
    .amplitude = {0.9, 1.1}, .ready_sd = 0.02, .joint_sd = 0.04,
    .switch_start = {0.25, 0.55}, .blend = {0.9, 1.5},
    .pool = "pool", .switching_pool = "switching-people", .stream_prefix = ""};
// Written down before it was implemented or run (docs/dataset.md, "The held-out people").
constexpr PopulationModel kHeldOut = {
    .height = {1.45, 2.00}, .distance = {0.42, 0.70}, .y_sd = 0.06,
    .shoulder_k = 0.105, .shoulder_pm = 0.08, .arm_k = 0.35, .arm_pm = 0.06,
    .lag = {0.25, 0.50}, .lag_demo_sd = 0.05, .gamma = {0.65, 1.5},
    .lean = {0.02, 0.22}, .head_side = {0.0, 0.14}, .habit_y_sd = 0.03, .habit_z_sd = 0.06,
    .perception_width = 0.14, .commit_omega = 5.0,
    .sway = {0.002, 0.010}, .noise_sd = 0.002,
    .duration = {2.0, 6.5}, .start = {0.0, 0.12}, .length = {0.62, 0.88}, .kappa = {0.7, 1.35},
    .amplitude = {0.8, 1.2}, .ready_sd = 0.03, .joint_sd = 0.06,
    .switch_start = {0.15, 0.65}, .blend = {0.7, 2.0},
    .pool = "heldout-people", .switching_pool = "heldout-people", .stream_prefix = "heldout/"};
// clang-format on

double draw(RandomStream& r, const Range& x) {
  return r.uniform(x.lo, x.hi);
}

Person draw_person(RandomStream& r, const PopulationModel& m) {
  Person p{};
  p.height = draw(r, m.height);
  p.distance = draw(r, m.distance);
  p.y_offset = r.normal(m.y_sd);
  p.arm_length = m.arm_k * p.height * r.uniform(1.0 - m.arm_pm, 1.0 + m.arm_pm);
  p.shoulder_half = m.shoulder_k * p.height * r.uniform(1.0 - m.shoulder_pm, 1.0 + m.shoulder_pm);
  p.lag = draw(r, m.lag);
  p.gamma = draw(r, m.gamma);
  p.lean = draw(r, m.lean);
  p.head_side = draw(r, m.head_side);
  for (int h = 0; h < 2; ++h) {
    for (int k = 0; k < kPlacements; ++k) {
      p.style_y[h][k] = r.normal(m.habit_y_sd);
      p.style_z[h][k] = r.normal(m.habit_z_sd);
    }
  }
  return p;
}

// The placements on the robot's body (base frame, for the robot's left side: y > 0; the other
// side mirrors y), and the detour a hand takes on the way: over the shoulder it rises above and
// in front of the shoulder before dropping behind it; under the arm it goes wide round it.
const V3 kPlacementAt[kPlacements] = {V3(0.02, 0.32, 0.06), V3(0.01, 0.30, 0.18),
                                      V3(0.00, 0.20, 0.56)};
const V3 kDetour[kPlacements] = {V3(0.04, 0.08, -0.03), V3(0.04, 0.05, 0.0), V3(0.06, 0.0, 0.10)};
// Level fraction of the robot arm (0 low, 0.5 level, 1 high) that each placement answers, and how
// sharply the person tells them apart.
constexpr double kPlacementLevel[kPlacements] = {0.0, 0.5, 1.0};

// How much the person commits to each placement, seeing the robot arm at level fraction a
// (perception width: PopulationModel::perception_width).
void placement_weights(double a, double width, double w[kPlacements]) {
  double sum = 0.0;
  for (int k = 0; k < kPlacements; ++k) {
    const double d = (a - kPlacementLevel[k]) / width;
    w[k] = std::exp(-0.5 * d * d);
    sum += w[k];
  }
  for (int k = 0; k < kPlacements; ++k)
    w[k] /= sum;
}

V3 lerp(const V3& a, const V3& b, double s) {
  return a + s * (b - a);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
const std::vector<std::string>& HugSimulator::classes() {
  static const std::vector<std::string> names = {"left_high", "middle", "right_high"};
  return names;
}

HugSimulator::HugSimulator(const RobotDescription& robot, double rate_hz, Population population)
    : rate_hz_(rate_hz), population_(population == Population::kHeldOut ? &kHeldOut : &kHome) {
  if (robot.chains.size() != 2) {
    throw std::runtime_error("the hug simulator needs a robot with two arm chains (left, right)");
  }
  left_ = robot.chains[0].to_arm_chain<7>();
  right_ = robot.chains[1].to_arm_chain<7>();
  for (const auto& n : robot.chains[0].joint_names())
    joint_names_.push_back(n);
  for (const auto& n : robot.chains[1].joint_names())
    joint_names_.push_back(n);
  for (const auto& c : robot.chains[0].capsules) {
    if (c.capsule.link >= 1) left_caps_.push_back(c.capsule);
  }
  for (const auto& c : robot.chains[1].capsules) {
    if (c.capsule.link >= 1) right_caps_.push_back(c.capsule);
  }
  wrap_z_low_ = fw::tip_position(left_, kWrap[kLow])(2);
  wrap_z_high_ = fw::tip_position(left_, kWrap[kHigh])(2);
}

std::vector<std::string> HugSimulator::header() const {
  std::vector<std::string> h = {"t"};
  for (const char* m : {"head", "left_wrist", "right_wrist"}) {
    for (const char* a : {"_x", "_y", "_z"})
      h.push_back(std::string(m) + a);
  }
  h.insert(h.end(), joint_names_.begin(), joint_names_.end());
  return h;
}

// The steps of HugSimulator::generate (private helpers with the simulator's robot).
struct HugSimulator::Impl {
  // The robot's plan: duration, timing, and per arm a rest, via and wrap configuration for the
  // class it starts in and the one it ends in.
  static RobotPlan draw_plan(const HugSimulator& sim, RandomStream& r, int from_class, int to_class,
                             double* duration) {
    const PopulationModel& m = *sim.population_;
    RobotPlan plan;
    *duration = draw(r, m.duration);
    plan.t0 = draw(r, m.start) * *duration;
    plan.tm = draw(r, m.length) * *duration;
    plan.kappa = draw(r, m.kappa);
    plan.switching = from_class != to_class;
    if (plan.switching) {
      // Home: the switch starts 25-55 % into the robot's motion and blends over 0.9-1.5 s
      // (Baxter's joints move at most 1.5 rad/s).
      plan.switch_t = plan.t0 + draw(r, m.switch_start) * plan.tm;
      plan.switch_duration = draw(r, m.blend);
    }
    for (int arm = 0; arm < 2; ++arm) {
      const auto& chain = arm == 0 ? sim.left_ : sim.right_;
      const Q7 mirror = arm == 0 ? Q7::Ones() : kMirror;
      const double amplitude = draw(r, m.amplitude);
      Q7 rest_noise;
      for (int j = 0; j < 7; ++j)
        rest_noise(j) = r.normal(m.ready_sd);
      const Q7 rest = clamp_to_limits(mirror.cwiseProduct(kReady) + rest_noise, chain);
      for (int k = 0; k < 2; ++k) {
        const int cls = k == 0 ? from_class : to_class;
        const Level lvl = kClassLevels[cls][arm];
        Q7 n_open, n_wrap;
        for (int j = 0; j < 7; ++j)
          n_open(j) = r.normal(m.joint_sd);
        for (int j = 0; j < 7; ++j)
          n_wrap(j) = r.normal(m.joint_sd);
        const Q7 open = rest + mirror.cwiseProduct(amplitude * (kOpen[lvl] - kReady)) + n_open;
        const Q7 wrap = clamp_to_limits(
            rest + mirror.cwiseProduct(amplitude * (kWrap[lvl] - kReady)) + n_wrap, chain);
        ArmPath& p = plan.path[k][arm];
        p.rest = rest;
        p.wrap = wrap;
        p.via = clamp_to_limits(2.0 * open - 0.5 * (rest + wrap), chain);
      }
    }
    return plan;
  }

  // One person in one demo: their body (Person), a reaction lag and the wobble of each marker.
  struct DemoPerson {
    const HugSimulator& sim;
    const Person& person;
    double lag = 0;
    double wob_a[9] = {}, wob_f[9] = {}, wob_p[9] = {};

    DemoPerson(const HugSimulator& s, const Person& p, RandomStream& r) : sim(s), person(p) {
      lag = std::max(0.03, person.lag + r.normal(sim.population_->lag_demo_sd));
      for (int k = 0; k < 9; ++k) {
        wob_a[k] = draw(r, sim.population_->sway);
        wob_f[k] = r.uniform(0.3, 1.2);
        wob_p[k] = r.uniform(0.0, 2.0 * kPi);
      }
    }

    // The person at frame i, responding to robot plan `pl` (the real one, or its unswitched
    // twin); `committed`/`committed_rate` carry the hands' commitment from frame to frame.
    void frame(const RobotPlan& pl, double t, int i, double (&committed)[2][kPlacements],
               double (&committed_rate)[2][kPlacements], const double (&noise)[9],
               double (&obs)[9]) const {
      // The person responds to where the robot was `lag` seconds ago.
      const double tl = t - lag;
      Q7 lql, lqr;
      pl.q(tl, lql, lqr);
      const double s = std::pow(pl.sigma(tl), person.gamma);
      const double zl = fw::tip_position(sim.left_, lql)(2);
      const double zr = fw::tip_position(sim.right_, lqr)(2);
      const double span = sim.wrap_z_high_ - sim.wrap_z_low_;
      const double a_left = std::clamp((zl - sim.wrap_z_low_) / span, 0.0, 1.0);
      const double a_right = std::clamp((zr - sim.wrap_z_low_) / span, 0.0, 1.0);

      const double xc = person.distance + 0.11 - person.lean * s;
      const double yc = person.y_offset;
      const double zsh = kFloorZ + 0.818 * person.height - 0.02 * s;
      V3 wrist[2];
      double raised[2];  // how far each hand goes up: 0 under the arm, 0.5 round the back, 1 over
      for (int h = 0; h < 2; ++h) {  // h = 0: person's left hand (robot's right side, -y)
        const double side = h == 0 ? -1.0 : 1.0;
        const V3 mirror(1.0, side, 1.0);
        double perceived[kPlacements];
        placement_weights(h == 0 ? a_left : a_right, sim.population_->perception_width, perceived);
        double* w = committed[h];
        double* wd = committed_rate[h];
        for (int k = 0; k < kPlacements; ++k) {
          if (i == 0) {
            w[k] = perceived[k];
          } else {  // semi-implicit Euler at the frame rate (omega dt <= 0.27 at 30 Hz: stable)
            const double om = sim.population_->commit_omega;
            wd[k] += (om * om * (perceived[k] - w[k]) - 2.0 * om * wd[k]) / sim.rate_hz_;
            w[k] += wd[k] / sim.rate_hz_;
          }
        }
        V3 target = V3::Zero();
        V3 detour = V3::Zero();
        raised[h] = 0.0;
        for (int k = 0; k < kPlacements; ++k) {
          const V3 habit(0.0, person.style_y[h][k], person.style_z[h][k]);
          target += w[k] * (kPlacementAt[k] + habit).cwiseProduct(mirror);
          detour += w[k] * kDetour[k].cwiseProduct(mirror);
          raised[h] += w[k] * kPlacementLevel[k];
        }
        const V3 shoulder(xc, yc + side * person.shoulder_half, zsh);
        const V3 rest(xc - 0.22, yc + side * (person.shoulder_half + 0.05), zsh - 0.40);
        const V3 goal = lerp(rest, target, s) + (4.0 * s * (1.0 - s)) * detour;
        V3 reach = goal - shoulder;
        const double n = reach.norm();
        if (n > person.arm_length) reach *= person.arm_length / n;
        wrist[h] = shoulder + reach;
      }
      const V3 head(xc - 1.3 * person.lean * s, yc + person.head_side * (raised[0] - raised[1]) * s,
                    kFloorZ + person.height + 0.03 - 0.05 * s);

      const double clean[9] = {head(0),     head(1),     head(2),     wrist[0](0), wrist[0](1),
                               wrist[0](2), wrist[1](0), wrist[1](1), wrist[1](2)};
      for (int k = 0; k < 9; ++k)
        obs[k] = clean[k] + wob_a[k] * std::sin(2.0 * kPi * wob_f[k] * t + wob_p[k]) + noise[k];
    }
  };

  // The commanded motion's arm-arm clearance and joint speed over the demo.
  struct Limits {
    double min_clear = 1e9;
    double max_ratio = 0.0;
    Q7 prev_l = Q7::Zero(), prev_r = Q7::Zero();
    fw::ChainFrames<double, 7> fl, fr;

    void add(const HugSimulator& sim, int i, const Q7& ql, const Q7& qr, double rate_hz) {
      fw::forward_kinematics(sim.left_, ql, fl);
      fw::forward_kinematics(sim.right_, qr, fr);
      for (const auto& cl : sim.left_caps_) {
        V3 a1, b1;
        fw::capsule_in_root(fl, cl, a1, b1);
        for (const auto& cr : sim.right_caps_) {
          V3 a2, b2;
          fw::capsule_in_root(fr, cr, a2, b2);
          min_clear =
              std::min(min_clear, fw::capsule_clearance(a1, b1, cl.radius, a2, b2, cr.radius));
        }
      }
      if (i > 0) {
        for (int j = 0; j < 7; ++j) {
          const auto uj = static_cast<std::size_t>(j);
          max_ratio = std::max(
              max_ratio, std::abs(ql(j) - prev_l(j)) * rate_hz / sim.left_.limit[uj].velocity);
          max_ratio = std::max(
              max_ratio, std::abs(qr(j) - prev_r(j)) * rate_hz / sim.right_.limit[uj].velocity);
        }
      }
      prev_l = ql;
      prev_r = qr;
    }
  };

  // One row of a demo table: t, the 9 observed columns, the 14 joints.
  static void put_row(Eigen::MatrixXd& table, int i, double t, const double (&obs)[9],
                      const Q7& q_left, const Q7& q_right) {
    table(i, 0) = t;
    for (int k = 0; k < 9; ++k)
      table(i, 1 + k) = obs[k];
    for (int j = 0; j < 7; ++j) {
      table(i, 10 + j) = q_left(j);
      table(i, 17 + j) = q_right(j);
    }
  }

  static void inject_glitch(const HugSimulator& sim, RandomStream& r, int frames,
                            GeneratedDemo& out) {
    // A glitching marker: one coordinate jumps 0.5-1.0 m for 4-12 frames (a marker swapped
    // with another or a reflection picked up), the kind of outlier the trainer's 4-sigma rule
    // removes. (A smaller jump can lie inside 4 sd of the between-person spread, e.g. head
    // height, and is then no outlier by the paper's definition.)
    const int col = r.integer(0, 8);
    const int len = r.integer(4, 12);
    const int start = r.integer(frames / 5, (4 * frames) / 5 - len);
    const double off = (r.uniform() < 0.5 ? -1.0 : 1.0) * r.uniform(0.5, 1.0);
    for (int i = start; i < start + len; ++i)
      out.table(i, 1 + col) += off;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s@%.3fs+%d",
                  sim.header()[static_cast<std::size_t>(col) + 1].c_str(),
                  static_cast<double>(start) / sim.rate_hz_, len);
    out.truth.glitch = buf;
  }
};

GeneratedDemo HugSimulator::generate(std::uint64_t seed, const std::string& stream,
                                     int person_index, int demo_index, int from_class, int to_class,
                                     bool allow_glitch, double outlier_fraction) const {
  const auto up = static_cast<std::uint64_t>(person_index);
  const auto ud = static_cast<std::uint64_t>(demo_index);
  const std::string pool = from_class == to_class ? population_->pool : population_->switching_pool;
  RandomStream prng(stream_seed(seed, pool, up, 0, 0));
  const Person person = draw_person(prng, *population_);
  const auto& names = classes();
  const std::string label = from_class == to_class
                                ? names[static_cast<std::size_t>(from_class)]
                                : names[static_cast<std::size_t>(from_class)] + "_to_" +
                                      names[static_cast<std::size_t>(to_class)];
  const std::string stream_name = population_->stream_prefix + stream + "/" + label;
  for (std::uint64_t attempt = 0; attempt < 50; ++attempt) {
    RandomStream r(stream_seed(seed, stream_name, up, ud, attempt));
    double duration = 0;
    const RobotPlan plan = Impl::draw_plan(*this, r, from_class, to_class, &duration);
    const Impl::DemoPerson who(*this, person, r);
    const bool glitch = allow_glitch && r.uniform() < outlier_fraction;

    // The commanded motion's arm-arm clearance and joint speeds, checked on a fixed 120 Hz grid
    // whatever the output rate, so that every rate accepts the same draws: the same hugs.
    // Arms closer than 2 cm, or a joint faster than its URDF velocity limit: draw it again.
    constexpr double kCheckHz = 120.0;
    Impl::Limits limits;
    const int checks = static_cast<int>(std::lround(duration * kCheckHz)) + 1;
    for (int i = 0; i < checks; ++i) {
      Q7 ql, qr;
      plan.q(static_cast<double>(i) / kCheckHz, ql, qr);
      limits.add(*this, i, ql, qr, kCheckHz);
    }
    if (limits.min_clear < 0.02 || limits.max_ratio > 1.0) continue;

    const int frames = static_cast<int>(std::lround(duration * rate_hz_)) + 1;
    GeneratedDemo out;
    out.table.resize(frames, 1 + 9 + 14);
    // A switching demo's twin: the same draws, noise and person, with the robot never switching
    // (RobotPlan::switching off). Written only on request (SynthOptions::unswitched_out).
    RobotPlan unswitched = plan;
    unswitched.switching = false;
    Eigen::MatrixXd twin;
    if (plan.switching) twin.resize(frames, 1 + 9 + 14);
    double twin_committed[2][kPlacements] = {}, twin_committed_rate[2][kPlacements] = {};
    // The placement a hand is committed to, and its rate: it follows the perceived placement
    // through a critically damped second-order response, so a change of mind moves the hand
    // like a reach (about 0.6 s, peak speed ~1 m/s for 35 cm), not in one frame.
    double committed[2][kPlacements] = {}, committed_rate[2][kPlacements] = {};
    for (int i = 0; i < frames; ++i) {
      const double t = static_cast<double>(i) / rate_hz_;
      Q7 ql, qr;
      plan.q(t, ql, qr);
      // The motion-capture noise (1 mm) is drawn once per frame, so the unswitched twin below
      // sees the same noise.
      double noise[9];
      for (double& v : noise)
        v = r.normal(population_->noise_sd);
      double obs[9];
      who.frame(plan, t, i, committed, committed_rate, noise, obs);
      if (plan.switching) {
        double twin_obs[9];
        who.frame(unswitched, t, i, twin_committed, twin_committed_rate, noise, twin_obs);
        Q7 tl, tr;
        unswitched.q(t, tl, tr);
        Impl::put_row(twin, i, t, twin_obs, tl, tr);
      }
      Impl::put_row(out.table, i, t, obs, ql, qr);
    }
    out.unswitched = std::move(twin);
    out.truth.label = label;
    out.truth.duration_s = duration;
    out.truth.lag_s = who.lag;
    out.truth.height_m = person.height;
    out.truth.distance_m = person.distance;
    out.truth.arm_length_m = person.arm_length;
    out.truth.switch_phase = plan.switching ? plan.sigma(plan.switch_t) : -1.0;
    out.truth.min_arm_clearance_m = limits.min_clear;
    out.truth.max_speed_ratio = limits.max_ratio;
    if (glitch) Impl::inject_glitch(*this, r, frames, out);
    return out;
  }
  throw std::runtime_error("synth: could not draw a demo within clearance and speed limits for " +
                           label);
}

namespace {

// Makes `dir` an empty folder to write a dataset into (SynthOptions::overwrite).
void prepare_output(const std::filesystem::path& dir, bool overwrite) {
  namespace fs = std::filesystem;
  if (!fs::exists(dir)) return;
  if (!fs::is_directory(dir))
    throw std::runtime_error("synth: " + dir.string() + " is not a folder");
  if (fs::is_empty(dir)) return;
  if (!overwrite) {
    throw std::runtime_error("synth: " + dir.string() +
                             " is not empty (pass --overwrite to replace an earlier bbip synth "
                             "dataset there)");
  }
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_directory()) continue;
    if (!e.is_regular_file() || e.path().extension() != ".csv") {
      throw std::runtime_error("synth: --overwrite: " + e.path().string() +
                               " is not something bbip synth writes; remove it first or write "
                               "elsewhere");
    }
  }
  for (const auto& e : fs::directory_iterator(dir))
    fs::remove_all(e.path());
}

}  // namespace

SynthResult synthesize(const SynthOptions& o, const RobotDescription& robot) {
  if (o.participants < 1 || o.demos_per_class < 1 || o.switching_demos < 0 ||
      o.switching_participants < 1 || !(o.rate_hz > 0)) {
    throw std::invalid_argument(
        "synth: participants, demos per class and switching people must "
        "be >= 1, switching demos >= 0, rate > 0");
  }
  prepare_output(o.out, o.overwrite);
  if (!o.unswitched_out.empty()) prepare_output(o.unswitched_out, o.overwrite);
  const auto start = std::chrono::steady_clock::now();
  const HugSimulator sim(robot, o.rate_hz, o.population);
  SynthResult res;
  res.header = sim.header();
  namespace fs = std::filesystem;
  char name[64];
  auto emit = [&](GeneratedDemo&& g, const fs::path& rel, const std::string& person) {
    fs::create_directories((o.out / rel).parent_path());
    write_csv(o.out / rel, res.header, g.table, 6);
    if (!o.unswitched_out.empty() && g.unswitched.size() > 0) {
      const fs::path twin = o.unswitched_out / rel.lexically_relative("switching");
      fs::create_directories(twin.parent_path());
      write_csv(twin, res.header, g.unswitched, 6);
    }
    g.truth.file = rel.generic_string();
    g.truth.person = person;
    res.demos.push_back(std::move(g.truth));
  };
  const auto& cls = HugSimulator::classes();
  for (int c = 0; c < static_cast<int>(cls.size()); ++c) {
    for (int p = 0; p < o.participants; ++p) {
      for (int d = 0; d < o.demos_per_class; ++d) {
        std::snprintf(name, sizeof name, "p%02d_d%02d.csv", p + 1, d + 1);
        emit(sim.generate(o.seed, "demo", p, d, c, c, true, o.outlier_fraction),
             fs::path(cls[static_cast<std::size_t>(c)]) / name, "p" + std::to_string(p + 1));
      }
    }
  }
  const int transitions[2][2] = {{0, 2}, {2, 0}};
  for (const auto& tr : transitions) {
    for (int k = 0; k < o.switching_demos; ++k) {
      const int p = k % o.switching_participants;
      const int d = k / o.switching_participants;
      std::snprintf(name, sizeof name, "s%02d_d%02d.csv", p + 1, d + 1);
      const std::string folder =
          cls[static_cast<std::size_t>(tr[0])] + "_to_" + cls[static_cast<std::size_t>(tr[1])];
      emit(sim.generate(o.seed, "switch", p, d, tr[0], tr[1], false, 0.0),
           fs::path("switching") / folder / name, "s" + std::to_string(p + 1));
    }
  }
  // Ground truth of what was drawn, for documentation and tests (not read by the trainer).
  std::ostringstream truth;
  truth << "file,label,person,duration_s,lag_s,height_m,distance_m,arm_length_m,switch_phase,"
           "glitch,min_arm_clearance_m,max_speed_ratio\n";
  for (const auto& d : res.demos) {
    char line[512];
    std::snprintf(line, sizeof line, "%s,%s,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%s,%.4f,%.4f\n",
                  d.file.c_str(), d.label.c_str(), d.person.c_str(), d.duration_s, d.lag_s,
                  d.height_m, d.distance_m, d.arm_length_m, d.switch_phase, d.glitch.c_str(),
                  d.min_arm_clearance_m, d.max_speed_ratio);
    truth << line;
  }
  blob::write_file_atomically(o.out / "synth_truth.csv", truth.str());
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace bbip::host
