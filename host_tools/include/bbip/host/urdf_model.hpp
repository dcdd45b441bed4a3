// Host-side robot description: URDF (via urdfdom) -> kinematic chains for firmware FK.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "bbip/fw/kinematics.hpp"

namespace bbip::host {

struct UrdfError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ChainJoint {
  std::string name;
  fw::Pose<double> origin;  // in the frame of the previous movable joint's child (or the root)
  fw::Vec3<double> axis;    // unit
  fw::JointLimit<double> limit;
};

struct ChainCapsule {
  std::string link_name;  // the URDF link whose collision element this came from
  std::string shape;      // "cylinder", "sphere" or "box"
  fw::Capsule<double> capsule;
};

// One serial chain from `root` to `tip`: movable joints in order, fixed joints collapsed.
struct ChainDescription {
  std::string root;
  std::string tip;
  std::vector<ChainJoint> joints;
  fw::Pose<double> tip_pose;           // in the last movable joint's child frame
  std::vector<ChainCapsule> capsules;  // collision shapes on the chain and its fixed side links
  std::vector<std::string> skipped;    // collision elements that are not capsule-able (meshes)

  std::vector<std::string> joint_names() const;

  // The firmware's fixed-size form; throws UrdfError if the chain has not exactly N joints.
  template <int N>
  fw::ArmChain<double, N> to_arm_chain() const {
    if (static_cast<int>(joints.size()) != N) {
      throw UrdfError("chain " + root + " -> " + tip + " has " + std::to_string(joints.size()) +
                      " movable joints, expected " + std::to_string(N));
    }
    fw::ArmChain<double, N> c;
    for (std::size_t i = 0; i < joints.size(); ++i) {
      c.joint_origin[i] = joints[i].origin;
      c.axis[i] = joints[i].axis;
      c.limit[i] = joints[i].limit;
    }
    c.tip = tip_pose;
    return c;
  }
};

struct RobotDescription {
  std::string name;
  std::filesystem::path source;
  std::vector<ChainDescription> chains;
};

// Parses `urdf_path` and extracts one chain per (root, tip) pair. Throws UrdfError with the
// file name on any failure (unparsable file, unknown link, tip not below root, prismatic or
// floating joints on the path, zero axis, missing limits on a revolute joint).
RobotDescription load_robot(const std::filesystem::path& urdf_path,
                            const std::vector<std::pair<std::string, std::string>>& chains);

// The project's default robot (host_tools/robots/bbip_dual_arm/robot.urdf), chains
// base -> left_gripper and base -> right_gripper.
std::filesystem::path default_robot_urdf();
RobotDescription load_default_robot();

}  // namespace bbip::host
