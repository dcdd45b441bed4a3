// The safety gate's capsule checks (issue 21): libccd's GJK decision against the closed-form
// segment distance, on hand-made cases and on 100,000 random configurations of the default robot,
// and the closed form against FCL (Debian libfcl-dev, test-only) as a second oracle.
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <memory>

#include <cstdio>
#include <random>

#include "bbip/fw/collision.hpp"
#include "bbip/host/urdf_model.hpp"

namespace {

using bbip::fw::check_capsules;
using bbip::fw::PairCheck;
using bbip::fw::PlacedCapsule;
using V3 = bbip::fw::Vec3<double>;

constexpr std::uint32_t kIterations = 64;

PlacedCapsule cap(V3 a, V3 b, double r) {
  return {a, b, r};
}

double clearance(const PlacedCapsule& p, const PlacedCapsule& q) {
  return bbip::fw::capsule_clearance(p.a, p.b, p.radius, q.a, q.b, q.radius);
}

// FCL's distance between two capsules (its capsules are centred, along z).
fcl::CollisionObjectd fcl_object(const PlacedCapsule& c) {
  const V3 d = c.b - c.a;
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = 0.5 * (c.a + c.b);
  if (d.norm() > 0) pose.linear() = Eigen::Quaterniond::FromTwoVectors(V3::UnitZ(), d).matrix();
  return fcl::CollisionObjectd(std::make_shared<fcl::Capsuled>(c.radius, d.norm()), pose);
}

double fcl_distance(const PlacedCapsule& p, const PlacedCapsule& q) {
  const fcl::CollisionObjectd a = fcl_object(p), b = fcl_object(q);
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  fcl::distance(&a, &b, request, result);
  return result.min_distance;
}

TEST(Collision, HandMadeCases) {
  const double m = 0.02;
  // Parallel, 10 cm between the axes, radii 3 cm each: clearance 4 cm.
  const auto a = cap(V3(0, 0, 0), V3(1, 0, 0), 0.03);
  const auto b = cap(V3(0, 0.1, 0), V3(1, 0.1, 0), 0.03);
  EXPECT_NEAR(clearance(a, b), 0.04, 1e-15);
  EXPECT_EQ(check_capsules(a, b, m, kIterations), PairCheck::kClear);
  EXPECT_EQ(check_capsules(a, b, 0.05, kIterations), PairCheck::kCollision);
  // Crossing at right angles, axes 1 cm apart: interpenetrating.
  const auto c = cap(V3(0.5, -1, 0.01), V3(0.5, 1, 0.01), 0.03);
  EXPECT_LT(clearance(a, c), 0.0);
  EXPECT_EQ(check_capsules(a, c, m, kIterations), PairCheck::kCollision);
  // Nested: a small capsule inside a large one.
  const auto big = cap(V3(0, 0, 0), V3(0, 0, 1), 0.2);
  const auto small = cap(V3(0, 0, 0.4), V3(0, 0.05, 0.6), 0.01);
  EXPECT_EQ(check_capsules(big, small, m, kIterations), PairCheck::kCollision);
  EXPECT_EQ(check_capsules(small, big, m, kIterations), PairCheck::kCollision);
  // Degenerate: two spheres (zero-length capsules), 10 cm apart, radii 4 cm: clearance 2 cm.
  const auto s1 = cap(V3(0, 0, 0), V3(0, 0, 0), 0.04);
  const auto s2 = cap(V3(0.1, 0, 0), V3(0.1, 0, 0), 0.04);
  EXPECT_NEAR(clearance(s1, s2), 0.02, 1e-15);
  EXPECT_EQ(check_capsules(s1, s2, 0.019, kIterations), PairCheck::kClear);
  EXPECT_EQ(check_capsules(s1, s2, 0.021, kIterations), PairCheck::kCollision);
  // A sphere against the end of a capsule, touching within a micrometre of the margin.
  const auto end = cap(V3(0.12 + m + 1e-4, 0, 0), V3(0.5, 0, 0), 0.08);
  EXPECT_EQ(check_capsules(s1, end, m, kIterations), PairCheck::kClear);
  const auto end2 = cap(V3(0.12 + m - 1e-4, 0, 0), V3(0.5, 0, 0), 0.08);
  EXPECT_EQ(check_capsules(s1, end2, m, kIterations), PairCheck::kCollision);
  // A pair of the default robot's arm capsules (configuration 39955 of the test below) that
  // libccd judged clear in metres, 14 mm inside the margin; in millimetres it is a collision.
  const auto u = cap(V3(0.34459823837775683, 0.12517403961295451, 0.11719812541447941),
                     V3(0.36533758684482398, 0.047047929346929231, 0.17607248587692878), 0.06);
  const auto v = cap(V3(0.39206161445173116, -0.038911855105293693, 0.26442557131140509),
                     V3(0.51621362461434961, -0.091474712891798662, 0.50066152190719548), 0.06);
  EXPECT_NEAR(clearance(u, v), 0.00613, 1e-5);
  EXPECT_EQ(check_capsules(u, v, m, kIterations), PairCheck::kCollision);
  // Out of iterations: counted, and never reported as clear.
  EXPECT_EQ(check_capsules(a, b, m, 0), PairCheck::kNotConverged);
}

TEST(Collision, RandomConfigurationsAgreeWithTheClosedForm) {
  const auto robot = bbip::host::load_default_robot();
  ASSERT_EQ(robot.chains.size(), 2u);
  const auto left = robot.chains[0].to_arm_chain<7>();
  const auto right = robot.chains[1].to_arm_chain<7>();
  std::mt19937_64 rng(21);
  const double margin = 0.02;
  long pairs = 0, disagree = 0, in_band = 0, not_converged = 0, collisions = 0;
  long fcl_pairs = 0, fcl_disagree = 0;
  double fcl_worst = 0;  // the largest |FCL - closed form| over clear pairs near the margin
  std::uint32_t most_calls = 0;
  bbip::fw::ChainFrames<double, 7> fl, fr;
  for (int n = 0; n < 100000; ++n) {
    Eigen::Matrix<double, 7, 1> ql, qr;
    for (int j = 0; j < 7; ++j) {
      const auto& ll = left.limit[static_cast<std::size_t>(j)];
      const auto& lr = right.limit[static_cast<std::size_t>(j)];
      ql(j) = std::uniform_real_distribution<double>(ll.lower, ll.upper)(rng);
      qr(j) = std::uniform_real_distribution<double>(lr.lower, lr.upper)(rng);
    }
    bbip::fw::forward_kinematics(left, ql, fl);
    bbip::fw::forward_kinematics(right, qr, fr);
    for (const auto& cl : robot.chains[0].capsules) {
      if (cl.capsule.link < 1) continue;
      PlacedCapsule p;
      bbip::fw::capsule_in_root(fl, cl.capsule, p.a, p.b);
      p.radius = cl.capsule.radius;
      for (const auto& cr : robot.chains[1].capsules) {
        if (cr.capsule.link < 1) continue;
        PlacedCapsule q;
        bbip::fw::capsule_in_root(fr, cr.capsule, q.a, q.b);
        q.radius = cr.capsule.radius;
        ++pairs;
        std::uint32_t calls = 0;
        const PairCheck got = check_capsules(p, q, margin, kIterations, &calls);
        most_calls = std::max(most_calls, calls);
        not_converged += got == PairCheck::kNotConverged ? 1 : 0;
        const double d = clearance(p, q);
        if (std::abs(d - margin) < 1e-6) {
          ++in_band;
          continue;
        }
        const bool want = d < margin;
        collisions += want ? 1 : 0;
        // FCL on every pair within 5 cm of the margin (the rest are far from the decision).
        if (std::abs(d - margin) < 0.05) {
          ++fcl_pairs;
          const double f = fcl_distance(p, q);
          if (d > 0) fcl_worst = std::max(fcl_worst, std::abs(f - d));
          if ((f < margin) != want) {  // the +-1e-6 m band is already left out
            if (++fcl_disagree <= 5) {
              ADD_FAILURE() << "configuration " << n << ": clearance " << d << " m, FCL " << f;
            }
          }
        }
        if ((got != PairCheck::kClear) != want) {
          if (++disagree <= 5) {
            ADD_FAILURE() << "configuration " << n << ": clearance " << d << " m, libccd says "
                          << static_cast<int>(got) << " after " << calls << " support calls; "
                          << p.a.transpose() << " | " << p.b.transpose() << " r " << p.radius
                          << " against " << q.a.transpose() << " | " << q.b.transpose() << " r "
                          << q.radius;
          }
        }
      }
    }
  }
  std::printf(
      "%ld capsule pairs: %ld within the margin, %ld in the +-1e-6 m band, %ld disagreements, "
      "%ld not converged, at most %u support calls (bound %u)\n",
      pairs, collisions, in_band, disagree, not_converged, most_calls, kIterations + 1);
  std::printf(
      "FCL on the %ld pairs within 5 cm of the margin: %ld decisions differ outside "
      "+-1e-6 m, largest |FCL - closed form| on clear pairs %.3g m\n",
      fcl_pairs, fcl_disagree, fcl_worst);
  EXPECT_EQ(disagree, 0);
  EXPECT_EQ(fcl_disagree, 0);
  EXPECT_GT(fcl_pairs, 10000);
  EXPECT_EQ(not_converged, 0);
  EXPECT_GT(collisions, 1000);  // the sample reaches the decision boundary from both sides
}

}  // namespace
