// Fixed-size forward kinematics of serial revolute chains: the one FK implementation of the
// project. The simulator, the evaluator and the safety gate all call forward_kinematics().
//
// A chain is described the way the host URDF parser extracts it (host_tools/src/urdf_model.cpp):
//   frame 0            = the chain's root link (e.g. `base`),
//   joint_origin[i]    = pose of joint i's frame in the frame of link i (all fixed joints on the
//                        path collapsed into it), at q_i = 0,
//   link frame i + 1   = link frame i * joint_origin[i] * Rot(axis[i], q[i]),
//   tip                = pose of the end-effector frame in link frame N.
// Capsules (conservative stand-ins for URDF collision cylinders, spheres and boxes) are given as
// segment end points in a link frame.
//
// No heap, no exceptions, no data-dependent loop counts; trig through detmath for bit-exact
// results across targets.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "bbip/detmath.hpp"

namespace bbip::fw {

template <typename S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Mat3 = Eigen::Matrix<S, 3, 3>;

// A rigid transform: x_parent = R * x_child + p.
template <typename S>
struct Pose {
  Mat3<S> R = Mat3<S>::Identity();
  Vec3<S> p = Vec3<S>::Zero();

  Pose operator*(const Pose& b) const {
    Pose out;
    out.R = R * b.R;
    out.p = R * b.p + p;
    return out;
  }
  Vec3<S> apply(const Vec3<S>& v) const { return R * v + p; }

  template <typename T>
  Pose<T> cast() const {
    Pose<T> out;
    out.R = R.template cast<T>();
    out.p = p.template cast<T>();
    return out;
  }
};

// Rotation by `angle` about the unit vector `axis` (Rodrigues' formula).
template <typename S>
Mat3<S> axis_rotation(const Vec3<S>& axis, S angle) {
  const S c = detmath::cos(angle);
  const S s = detmath::sin(angle);
  const S v = S(1) - c;
  const S x = axis(0);
  const S y = axis(1);
  const S z = axis(2);
  Mat3<S> r;
  r << c + x * x * v, x * y * v - z * s, x * z * v + y * s,  //
      y * x * v + z * s, c + y * y * v, y * z * v - x * s,   //
      z * x * v - y * s, z * y * v + x * s, c + z * z * v;
  return r;
}

// Roll-pitch-yaw (URDF convention: R = Rz(yaw) * Ry(pitch) * Rx(roll)).
template <typename S>
Mat3<S> rpy_rotation(S roll, S pitch, S yaw) {
  const S cr = detmath::cos(roll), sr = detmath::sin(roll);
  const S cp = detmath::cos(pitch), sp = detmath::sin(pitch);
  const S cy = detmath::cos(yaw), sy = detmath::sin(yaw);
  Mat3<S> r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

template <typename S>
struct JointLimit {
  S lower = S(0);
  S upper = S(0);
  S velocity = S(0);  // rad/s
  S effort = S(0);    // N m
};

// A capsule: all points within `radius` of the segment [a, b], in the frame of link `link`
// (0 = chain root, i + 1 = child link of joint i).
template <typename S>
struct Capsule {
  std::int32_t link = 0;
  Vec3<S> a = Vec3<S>::Zero();
  Vec3<S> b = Vec3<S>::Zero();
  S radius = S(0);
};

template <typename S, int N>
struct ArmChain {
  static constexpr int kJoints = N;
  std::array<Pose<S>, N> joint_origin{};
  std::array<Vec3<S>, N> axis{};
  std::array<JointLimit<S>, N> limit{};
  Pose<S> tip{};
};

template <typename S, int N>
struct ChainFrames {
  std::array<Pose<S>, N + 1> link{};  // link[0] = root (identity), link[i + 1] = child of joint i
  Pose<S> tip{};
};

// The step of every FK here: the child link frame of a revolute joint at angle q, from its
// parent link's frame, the joint's origin and its axis.
template <typename S>
Pose<S> joint_child_frame(const Pose<S>& parent, const Pose<S>& origin, const Vec3<S>& axis, S q) {
  Pose<S> joint;
  joint.R = axis_rotation<S>(axis, q);
  return (parent * origin) * joint;
}

template <typename S, int N>
void forward_kinematics(const ArmChain<S, N>& chain, const Eigen::Matrix<S, N, 1>& q,
                        ChainFrames<S, N>& out) {
  out.link[0] = Pose<S>{};
  for (int i = 0; i < N; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    out.link[ui + 1] =
        joint_child_frame(out.link[ui], chain.joint_origin[ui], chain.axis[ui], q(i));
  }
  out.tip = out.link[static_cast<std::size_t>(N)] * chain.tip;
}

// End-effector position only (convenience for the simulator and the evaluator).
template <typename S, int N>
Vec3<S> tip_position(const ArmChain<S, N>& chain, const Eigen::Matrix<S, N, 1>& q) {
  ChainFrames<S, N> f;
  forward_kinematics(chain, q, f);
  return f.tip.p;
}

// A capsule's segment end points in the chain root frame.
template <typename S, int N>
void capsule_in_root(const ChainFrames<S, N>& frames, const Capsule<S>& c, Vec3<S>& a, Vec3<S>& b) {
  const auto& pose = frames.link[static_cast<std::size_t>(c.link)];
  a = pose.apply(c.a);
  b = pose.apply(c.b);
}

}  // namespace bbip::fw
