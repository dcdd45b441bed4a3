// Capsule checks for the safety gate (issue 21): the closed-form segment-segment distance
// (Ericson, Real-Time Collision Detection, 5.1.9) for the reported clearance, and libccd's GJK
// for the collision decision, with the margin in the support function and a bounded number of
// iterations. No heap: ccdGJKIntersect keeps its simplex on the stack (no EPA, no polytope).
#pragma once

#include <ccd/ccd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "bbip/fw/kinematics.hpp"

namespace bbip::fw {

// Distance between the segments [p1, q1] and [p2, q2] (either may have zero length).
template <typename S>
S segment_distance(const Vec3<S>& p1, const Vec3<S>& q1, const Vec3<S>& p2, const Vec3<S>& q2) {
  const S eps = S(1e-12);
  const Vec3<S> d1 = q1 - p1;
  const Vec3<S> d2 = q2 - p2;
  const Vec3<S> r = p1 - p2;
  const S a = d1.squaredNorm();
  const S e = d2.squaredNorm();
  const S f = d2.dot(r);
  S s = S(0);
  S t = S(0);
  if (a <= eps && e <= eps) return r.norm();
  if (a <= eps) {
    t = std::clamp(f / e, S(0), S(1));
  } else {
    const S c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, S(0), S(1));
    } else {
      const S b = d1.dot(d2);
      const S denom = a * e - b * b;
      s = denom > eps ? std::clamp((b * f - c * e) / denom, S(0), S(1)) : S(0);
      t = (b * s + f) / e;
      if (t < S(0)) {
        t = S(0);
        s = std::clamp(-c / a, S(0), S(1));
      } else if (t > S(1)) {
        t = S(1);
        s = std::clamp((b - c) / a, S(0), S(1));
      }
    }
  }
  return ((p1 + d1 * s) - (p2 + d2 * t)).norm();
}

// Signed clearance between two capsules in one frame: the distance between their surfaces,
// negative when they interpenetrate.
template <typename S>
S capsule_clearance(const Vec3<S>& a1, const Vec3<S>& b1, S r1, const Vec3<S>& a2,
                    const Vec3<S>& b2, S r2) {
  return segment_distance(a1, b1, a2, b2) - r1 - r2;
}

// A capsule placed in the robot's base frame.
struct PlacedCapsule {
  Vec3<double> a = Vec3<double>::Zero();
  Vec3<double> b = Vec3<double>::Zero();
  double radius = 0.0;
};

enum class PairCheck : std::uint8_t {
  kClear = 0,         // farther apart than the margin
  kCollision = 1,     // within the margin (touching or interpenetrating included)
  kNotConverged = 2,  // GJK used its iterations up: treated as a collision by the gate
};

namespace detail {

// libccd's view of a capsule: its segment, inflated by `inflate` (its radius plus half the
// margin), and a count of the support calls, which tells a GJK that ran out of iterations.
struct GjkCapsule {
  const PlacedCapsule* capsule;
  double inflate;
  std::uint32_t* support_calls;
};

// libccd works in millimetres here: its degeneracy tests are absolute (DBL_EPSILON on dot
// products and squared lengths), and in metres they misjudged 6 of 10 million arm capsule pairs
// of the default robot, one of them 14 mm inside the margin (Collision.RandomConfigurations...).
// The decision is the same in any unit; in millimetres those tolerances sit far below the
// geometry.
constexpr double kGjkUnitsPerMetre = 1000.0;

inline void gjk_capsule_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* g = static_cast<const GjkCapsule*>(obj);
  const Vec3<double> d(dir->v[0], dir->v[1], dir->v[2]);
  const Vec3<double>& end =
      d.dot(g->capsule->b - g->capsule->a) > 0.0 ? g->capsule->b : g->capsule->a;
  const double n = d.norm();
  const Vec3<double> p =
      kGjkUnitsPerMetre * (n > 0.0 ? Vec3<double>(end + (g->inflate / n) * d) : end);
  out->v[0] = p.x();
  out->v[1] = p.y();
  out->v[2] = p.z();
  ++*g->support_calls;
}

inline void gjk_capsule_center(const void* obj, ccd_vec3_t* out) {
  const auto* g = static_cast<const GjkCapsule*>(obj);
  const Vec3<double> c = (0.5 * kGjkUnitsPerMetre) * (g->capsule->a + g->capsule->b);
  out->v[0] = c.x();
  out->v[1] = c.y();
  out->v[2] = c.z();
}

}  // namespace detail

// Whether two capsules come within `margin` of each other, decided by libccd's GJK on the
// capsules inflated by half the margin each, in at most `max_iterations` iterations. GJK calls
// the support functions once before its loop and once per iteration; a "no intersection" after
// max_iterations + 1 calls may be a loop that ran out, so it is reported as kNotConverged (a
// decision in the very last iteration is reported so too: the safe side). `iterations` (optional)
// gets the support calls used.
inline PairCheck check_capsules(const PlacedCapsule& p, const PlacedCapsule& q, double margin,
                                std::uint32_t max_iterations, std::uint32_t* iterations = nullptr) {
  std::uint32_t calls_p = 0, calls_q = 0;
  const detail::GjkCapsule gp{&p, p.radius + 0.5 * margin, &calls_p};
  const detail::GjkCapsule gq{&q, q.radius + 0.5 * margin, &calls_q};
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = detail::gjk_capsule_support;
  ccd.support2 = detail::gjk_capsule_support;
  ccd.center1 = detail::gjk_capsule_center;
  ccd.center2 = detail::gjk_capsule_center;
  ccd.max_iterations = max_iterations;
  const int hit = ccdGJKIntersect(&gp, &gq, &ccd);
  if (iterations != nullptr) *iterations = calls_p;
  if (hit != 0) return PairCheck::kCollision;
  if (std::uint64_t{calls_p} >= std::uint64_t{max_iterations} + 1) return PairCheck::kNotConverged;
  return PairCheck::kClear;
}

}  // namespace bbip::fw
