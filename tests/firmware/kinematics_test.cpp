// Forward kinematics: hand-computed poses, an independent FK (KDL) on the original Baxter URDF,
// the project's own URDF against the original, and URDF parsing errors.
#include <gtest/gtest.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>

#include <filesystem>
#include <fstream>
#include <random>

#include "../tools/scratch_dir.hpp"
#include "bbip/fw/kinematics.hpp"
#include "bbip/host/urdf_model.hpp"

namespace {

namespace fs = std::filesystem;
using bbip::fw::Vec3;
using Q7 = Eigen::Matrix<double, 7, 1>;

const fs::path kBaxter = fs::path(BBIP_SHARED_DIR) / "robots/baxter/baxter.urdf";

// The original Baxter URDF is not part of this repository: it sits in the shared folder beside
// it (../shared, as on the CI machine). A checkout elsewhere skips the comparisons against it,
// and says so; they run, and can fail, wherever the file is.
#define BBIP_NEED_ORIGINAL_BAXTER()                                              \
  do {                                                                           \
    if (!fs::exists(kBaxter))                                                    \
      GTEST_SKIP() << "cannot run here: no original Baxter URDF at " << kBaxter; \
  } while (0)
const std::vector<std::pair<std::string, std::string>> kArms = {{"base", "left_gripper"},
                                                                {"base", "right_gripper"}};

// Independent FK: KDL's chain solver, with the chain built straight from urdfdom's model the way
// ROS's kdl_parser does it (fixed joints kept as segments, quaternions converted by KDL).
KDL::Chain kdl_chain(const urdf::ModelInterface& model, const std::string& root,
                     const std::string& tip) {
  std::vector<urdf::JointConstSharedPtr> joints;
  for (auto link = model.getLink(tip); link->name != root;
       link = model.getLink(link->parent_joint->parent_link_name)) {
    joints.push_back(link->parent_joint);
  }
  KDL::Chain chain;
  for (auto it = joints.rbegin(); it != joints.rend(); ++it) {
    const auto& j = **it;
    const auto& o = j.parent_to_joint_origin_transform;
    const KDL::Frame f(
        KDL::Rotation::Quaternion(o.rotation.x, o.rotation.y, o.rotation.z, o.rotation.w),
        KDL::Vector(o.position.x, o.position.y, o.position.z));
    if (j.type == urdf::Joint::FIXED) {
      chain.addSegment(KDL::Segment(j.child_link_name, KDL::Joint(KDL::Joint::None), f));
    } else {
      const KDL::Vector axis = f.M * KDL::Vector(j.axis.x, j.axis.y, j.axis.z);
      chain.addSegment(
          KDL::Segment(j.child_link_name, KDL::Joint(j.name, f.p, axis, KDL::Joint::RotAxis), f));
    }
  }
  return chain;
}

TEST(Kinematics, HandComputedSingleJoint) {
  // Joint 0 at (1, 0, 0) rotating about z; tip 1 m further along the link's x axis.
  bbip::fw::ArmChain<double, 1> c;
  c.joint_origin[0].p = Vec3<double>(1, 0, 0);
  c.axis[0] = Vec3<double>(0, 0, 1);
  c.tip.p = Vec3<double>(1, 0, 0);
  Eigen::Matrix<double, 1, 1> q;
  q << 1.5707963267948966;
  const Vec3<double> p = bbip::fw::tip_position(c, q);
  EXPECT_NEAR(p(0), 1.0, 1e-15);
  EXPECT_NEAR(p(1), 1.0, 1e-15);
  EXPECT_NEAR(p(2), 0.0, 1e-15);
}

TEST(Kinematics, HandComputedTwoLinkPlanar) {
  // Planar 2R arm, links 0.5 and 0.3 along x, both joints about z:
  // tip = (0.5 cos q1 + 0.3 cos(q1 + q2), 0.5 sin q1 + 0.3 sin(q1 + q2), 0).
  bbip::fw::ArmChain<double, 2> c;
  c.axis = {Vec3<double>(0, 0, 1), Vec3<double>(0, 0, 1)};
  c.joint_origin[1].p = Vec3<double>(0.5, 0, 0);
  c.tip.p = Vec3<double>(0.3, 0, 0);
  Eigen::Vector2d q(0.3, -1.1);
  const Vec3<double> p = bbip::fw::tip_position(c, q);
  EXPECT_NEAR(p(0), 0.5 * std::cos(0.3) + 0.3 * std::cos(-0.8), 1e-15);
  EXPECT_NEAR(p(1), 0.5 * std::sin(0.3) + 0.3 * std::sin(-0.8), 1e-15);
  EXPECT_NEAR(p(2), 0.0, 1e-15);
}

TEST(Kinematics, RotationAboutTiltedAxis) {
  // 120 degrees about (1,1,1)/sqrt(3) permutes the axes: x -> y -> z -> x.
  const Vec3<double> axis = Vec3<double>(1, 1, 1).normalized();
  const auto R = bbip::fw::axis_rotation<double>(axis, 2.0 * 3.14159265358979323846 / 3.0);
  EXPECT_TRUE((R * Vec3<double>(1, 0, 0)).isApprox(Vec3<double>(0, 1, 0), 1e-15));
  EXPECT_TRUE((R * Vec3<double>(0, 1, 0)).isApprox(Vec3<double>(0, 0, 1), 1e-15));
}

TEST(Kinematics, DefaultRobotAtZeroByHand) {
  // Left arm at q = 0, composed by hand from the URDF numbers. The mount is yawed 0.7854 about z.
  // s1's frame is pitched -90 deg about x (its y axis points down), e0's frame is (+90 x, +90 z)
  // from there, so its z axis runs along the arm and its x axis points down (mount -z); e1/w1
  // and e0/w0/w2 repeat that pattern. Hence, in the mount frame:
  //   along the arm (x): s0 0.055695, s1 0.069, e0 0.102, e1 0.26242 (its z part), w0 0.10359,
  //                      w1 0.2707, w2 0.115975, hand 0.11355, gripper 0.025;
  //   up (z):            s0 0.011038, s1 0.27035, then e1's 0.069 and w1's 0.01 point down.
  const auto robot = bbip::host::load_default_robot();
  const auto left = robot.chains[0].to_arm_chain<7>();
  const Vec3<double> p = bbip::fw::tip_position(left, Q7::Zero().eval());
  const double reach =
      0.055695 + 0.069 + 0.102 + 0.26242 + 0.10359 + 0.2707 + 0.115975 + 0.11355 + 0.025;
  const double up = 0.011038 + 0.27035 - 0.069 - 0.01;
  const double yaw = 0.7854;
  EXPECT_NEAR(p(0), 0.024645 + reach * std::cos(yaw), 1e-6);
  EXPECT_NEAR(p(1), 0.219645 + reach * std::sin(yaw), 1e-6);
  EXPECT_NEAR(p(2), 0.118588 + up, 1e-6);
}

// The firmware FK of both arms (chains read by our loader from chain_file) against KDL's (chains
// built from kdl_file): the worst tip position and rotation error over 1000 random configurations
// per arm, within the limits.
struct FkError {
  double position = 0.0;  // m
  double rotation = 0.0;  // largest |R_ours - R_kdl| entry
};
FkError fk_error_against_kdl(const fs::path& kdl_file, const fs::path& chain_file) {
  const auto model = urdf::parseURDFFile(kdl_file.string());
  if (!model) {
    ADD_FAILURE() << "urdfdom cannot parse " << kdl_file;
    return {1e9, 1e9};
  }
  const auto robot = bbip::host::load_robot(chain_file, kArms);
  std::mt19937_64 rng(42);
  FkError worst;
  for (std::size_t arm = 0; arm < 2; ++arm) {
    KDL::Chain kc = kdl_chain(*model, kArms[arm].first, kArms[arm].second);
    EXPECT_EQ(kc.getNrOfJoints(), 7u);
    KDL::ChainFkSolverPos_recursive solver(kc);
    const auto chain = robot.chains[arm].to_arm_chain<7>();
    for (int trial = 0; trial < 1000; ++trial) {
      Q7 q;
      KDL::JntArray jq(7);
      for (int j = 0; j < 7; ++j) {
        const auto& lim = chain.limit[static_cast<std::size_t>(j)];
        q(j) = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
        jq(static_cast<unsigned>(j)) = q(j);
      }
      KDL::Frame f;
      EXPECT_GE(solver.JntToCart(jq, f), 0);
      bbip::fw::ChainFrames<double, 7> frames;
      bbip::fw::forward_kinematics(chain, q, frames);
      worst.position =
          std::max(worst.position, (frames.tip.p - Vec3<double>(f.p.x(), f.p.y(), f.p.z())).norm());
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
          worst.rotation = std::max(
              worst.rotation, std::abs(frames.tip.R(r, c) -
                                       f.M(static_cast<unsigned>(r), static_cast<unsigned>(c))));
        }
      }
    }
  }
  return worst;
}

// Both are double-precision compositions of the same ~10 transforms in different orders, so they
// agree to a few ulps of a 1 m reach: measured 6.8e-16 m in position and 7.8e-16 in the rotation
// entries, on either file (build/release/bin/kinematics_test --gtest_filter=*Kdl*). The bound,
// 1e-14, is over ten times that; a wrong axis, sign or origin anywhere is off by millimetres.
constexpr double kFkBound = 1e-14;

TEST(Kinematics, MatchesKdlOnCommittedRobotRandomJoints) {
  const fs::path urdf = bbip::host::default_robot_urdf();
  const FkError e = fk_error_against_kdl(urdf, urdf);
  std::printf(
      "committed robot: worst FK error vs KDL over 2000 random configurations: "
      "position %.3g m, rotation %.3g\n",
      e.position, e.rotation);
  EXPECT_LT(e.position, kFkBound);
  EXPECT_LT(e.rotation, kFkBound);
}

TEST(Kinematics, MatchesKdlOnOriginalBaxterRandomJoints) {
  BBIP_NEED_ORIGINAL_BAXTER();
  // Our loader on the original, and the committed robot's chains, against KDL on the original.
  for (const fs::path& chains : {kBaxter, bbip::host::default_robot_urdf()}) {
    const FkError e = fk_error_against_kdl(kBaxter, chains);
    std::printf(
        "KDL on the original Baxter, our chains from %s: worst FK error over 2000 random "
        "configurations: position %.3g m, rotation %.3g\n",
        chains.filename().c_str(), e.position, e.rotation);
    EXPECT_LT(e.position, kFkBound);
    EXPECT_LT(e.rotation, kFkBound);
  }
}

TEST(Kinematics, FloatFkAgreesWithDouble) {
  const auto robot = bbip::host::load_default_robot();
  const auto chain = robot.chains[1].to_arm_chain<7>();
  bbip::fw::ArmChain<float, 7> fchain;
  for (std::size_t j = 0; j < 7; ++j) {
    fchain.joint_origin[j] = chain.joint_origin[j].cast<float>();
    fchain.axis[j] = chain.axis[j].cast<float>();
  }
  fchain.tip = chain.tip.cast<float>();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    Q7 q;
    for (int j = 0; j < 7; ++j)
      q(j) = std::uniform_real_distribution<double>(-1.5, 1.5)(rng);
    const Vec3<double> pd = bbip::fw::tip_position(chain, q);
    const Vec3<float> pf = bbip::fw::tip_position(fchain, q.cast<float>().eval());
    EXPECT_LT((pf.cast<double>() - pd).norm(), 5e-6);
  }
}

TEST(Urdf, OriginalBaxterParsesWithTheSameArms) {
  BBIP_NEED_ORIGINAL_BAXTER();
  const auto ours = bbip::host::load_default_robot();
  const auto original = bbip::host::load_robot(kBaxter, kArms);
  ASSERT_EQ(original.name, "baxter");
  for (std::size_t arm = 0; arm < 2; ++arm) {
    const auto& a = ours.chains[arm];
    const auto& b = original.chains[arm];
    ASSERT_EQ(a.joint_names(), b.joint_names());
    for (std::size_t j = 0; j < a.joints.size(); ++j) {
      EXPECT_TRUE(a.joints[j].origin.R.isApprox(b.joints[j].origin.R, 1e-12));
      EXPECT_TRUE(a.joints[j].origin.p.isApprox(b.joints[j].origin.p, 1e-12));
      EXPECT_EQ(a.joints[j].limit.lower, b.joints[j].limit.lower);
      EXPECT_EQ(a.joints[j].limit.upper, b.joints[j].limit.upper);
      EXPECT_EQ(a.joints[j].limit.velocity, b.joints[j].limit.velocity);
    }
    // The arm capsules (links >= 1) are the same; the root-frame shapes differ on purpose
    // (Baxter: head spheres and tiny sensor spheres; ours: an estimated torso cylinder).
    std::vector<bbip::fw::Capsule<double>> ca, cb;
    for (const auto& c : a.capsules) {
      if (c.capsule.link >= 1) ca.push_back(c.capsule);
    }
    for (const auto& c : b.capsules) {
      if (c.capsule.link >= 1) cb.push_back(c.capsule);
    }
    ASSERT_EQ(ca.size(), 10u);
    ASSERT_EQ(ca.size(), cb.size());
    for (const auto& c : ca) {
      bool found = false;
      for (const auto& d : cb) {
        found |= c.link == d.link && c.radius == d.radius && c.a.isApprox(d.a, 1e-9) &&
                 c.b.isApprox(d.b, 1e-9);
      }
      EXPECT_TRUE(found) << "capsule on link " << c.link << " not in the original";
    }
    EXPECT_FALSE(b.skipped.empty());  // Baxter's torso and pedestal meshes
  }
  EXPECT_EQ(ours.chains[0].joints[1].limit.lower, -2.147);
  EXPECT_EQ(ours.chains[0].joints[3].limit.upper, 2.618);
}

TEST(Urdf, CylinderBecomesEnclosingCapsule) {
  const auto robot = bbip::host::load_default_robot();
  // left_upper_shoulder: cylinder r 0.06, length 0.2722, centred at z = 0.1361 in link 1.
  const auto& caps = robot.chains[0].capsules;
  const auto it = std::find_if(caps.begin(), caps.end(),
                               [](const auto& c) { return c.link_name == "left_upper_shoulder"; });
  ASSERT_NE(it, caps.end());
  EXPECT_EQ(it->capsule.link, 1);
  EXPECT_DOUBLE_EQ(it->capsule.radius, 0.06);
  EXPECT_TRUE(it->capsule.a.isApprox(Vec3<double>(0, 0, 0), 1e-12) || it->capsule.a.norm() < 1e-12);
  EXPECT_TRUE(it->capsule.b.isApprox(Vec3<double>(0, 0, 0.2722), 1e-12));
}

TEST(Urdf, ErrorsAreReported) {
  const bbip::test::ScratchDir dir("urdf_test");
  EXPECT_THROW(bbip::host::load_robot(dir / "missing.urdf", kArms), bbip::host::UrdfError);
  { std::ofstream(dir / "garbage.urdf") << "<robot name='x'><link name='a'/><oops"; }
  EXPECT_THROW(bbip::host::load_robot(dir / "garbage.urdf", kArms), bbip::host::UrdfError);
  // Bad chains in a good file (the committed robot, so the file is always there).
  const fs::path good = bbip::host::default_robot_urdf();
  ASSERT_NO_THROW(bbip::host::load_robot(good, kArms));
  EXPECT_THROW(bbip::host::load_robot(good, {{"base", "no_such_link"}}), bbip::host::UrdfError);
  EXPECT_THROW(bbip::host::load_robot(good, {{"left_gripper", "base"}}), bbip::host::UrdfError);
  {
    std::ofstream(dir / "prismatic.urdf")
        << "<robot name='p'><link name='a'/><link name='b'/>"
           "<joint name='j' type='prismatic'><parent link='a'/><child link='b'/>"
           "<axis xyz='1 0 0'/><limit lower='0' upper='1' velocity='1' "
           "effort='1'/></joint></robot>";
  }
  try {
    bbip::host::load_robot(dir / "prismatic.urdf", {{"a", "b"}});
    FAIL() << "prismatic joint accepted";
  } catch (const bbip::host::UrdfError& e) {
    EXPECT_NE(std::string(e.what()).find("'j'"), std::string::npos) << e.what();
  }
  const auto robot = bbip::host::load_default_robot();
  EXPECT_THROW(robot.chains[0].to_arm_chain<6>(), bbip::host::UrdfError);
}

}  // namespace
