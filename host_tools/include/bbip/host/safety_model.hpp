// The safety model the trainer writes into the blob (format 1.3; docs/safety.md): the commanded
// joints' chains and limits, the robot's capsules, the pairs the gate checks and the keep-out
// sphere, from the config's robot (URDF) and `safety` section.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "bbip/host/config.hpp"
#include "bbip/host/urdf_model.hpp"

namespace bbip::host {

struct SafetyModel {
  std::vector<float> joints;           // Dc x blob::safety::kJointColumns (ROBO)
  std::vector<float> capsules;         // N x blob::safety::kCapsuleColumns (CAPS)
  std::vector<std::uint32_t> pairs;    // P x 2 (CPAI)
  std::array<float, 3> params{};       // SAFE
  std::vector<std::uint32_t> keepout;  // 3 observed DoF indices (KEEP), or empty
  // For reports (not in the blob): each capsule's URDF link, and why pairs were left out.
  std::vector<std::string> capsule_links;
  int adjacent_pairs = 0;   // on the same or neighbouring links, or both on the fixed root
  int zero_pose_pairs = 0;  // within the margin with every joint at 0 (in contact by design)

  bool empty() const { return joints.empty(); }
  int capsule_count() const { return static_cast<int>(capsules.size() / 9); }
  int pair_count() const { return static_cast<int>(pairs.size() / 2); }
};

// The robot the config names (its `robot` section; none: the project's default robot).
RobotDescription robot_of(const Config& config);

// Builds the safety model of `config` (empty when it has no `safety` section). Throws ConfigError
// when the controlled DoFs are not the chains' joints in chain order, the chains do not share a
// root, a joint has no finite position limits or no velocity limit, or the robot has more
// capsules or pairs than the format takes.
SafetyModel build_safety_model(const Config& config);

}  // namespace bbip::host
