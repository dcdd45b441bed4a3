#include "bbip/host/safety_model.hpp"

#include <cmath>
#include <cstdio>

#include "bbip/blob/format.hpp"
#include "bbip/fw/collision.hpp"

namespace bbip::host {

RobotDescription robot_of(const Config& config) {
  if (config.robot.urdf.empty()) return load_default_robot();
  return load_robot(config.robot.urdf, config.robot.chains);
}

SafetyModel build_safety_model(const Config& config) {
  namespace s = blob::safety;
  SafetyModel m;
  if (!config.safety.enabled) return m;
  const std::string file = config.path.string();
  const RobotDescription robot = robot_of(config);
  const SafetyConfig& sc = config.safety;
  // The joints: the chains' in order must be the controlled DoFs.
  std::vector<std::string> names;
  for (const auto& ch : robot.chains) {
    if (ch.root != robot.chains.front().root) {
      throw ConfigError(file + ": safety: every chain must hang off one root ('" +
                        robot.chains.front().root + "', '" + ch.root + "')");
    }
    for (const auto& j : ch.joints)
      names.push_back(j.name);
  }
  if (names != config.columns.controlled) {
    std::string list;
    for (const auto& n : names)
      list += (list.empty() ? "" : ", ") + n;
    throw ConfigError(file +
                      ": safety: the controlled DoFs must be the robot chains' joints in "
                      "chain order: " +
                      list);
  }
  if (robot.chains.size() > s::kMaxChains) {
    throw ConfigError(file + ": safety: at most " + std::to_string(s::kMaxChains) + " chains");
  }
  for (std::size_t c = 0; c < robot.chains.size(); ++c) {
    for (const auto& j : robot.chains[c].joints) {
      if (!std::isfinite(j.limit.lower) || !std::isfinite(j.limit.upper) ||
          !(j.limit.velocity > 0)) {
        throw ConfigError(file + ": safety: joint '" + j.name +
                          "' needs finite position limits and a velocity limit in the URDF");
      }
      std::vector<float> row(s::kJointColumns, 0.0f);
      row[s::kJointChain] = static_cast<float>(c);
      const auto at = [](int first, int i) {
        return static_cast<std::size_t>(first) + static_cast<std::size_t>(i);
      };
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b)
          row[at(s::kJointRotation, 3 * a + b)] = static_cast<float>(j.origin.R(a, b));
        row[at(s::kJointPosition, a)] = static_cast<float>(j.origin.p(a));
        row[at(s::kJointAxis, a)] = static_cast<float>(j.axis(a));
      }
      row[s::kJointLower] = static_cast<float>(j.limit.lower);
      row[s::kJointUpper] = static_cast<float>(j.limit.upper);
      row[s::kJointVelocity] = static_cast<float>(j.limit.velocity);
      row[s::kJointAcceleration] = static_cast<float>(j.limit.velocity / sc.time_to_full_speed_s);
      m.joints.insert(m.joints.end(), row.begin(), row.end());
    }
  }
  // The capsules: the root's once (every chain lists them), then each chain's links.
  struct Cap {
    int chain, link;
    fw::Capsule<double> c;
  };
  std::vector<Cap> caps;
  for (std::size_t c = 0; c < robot.chains.size(); ++c) {
    for (const auto& cc : robot.chains[c].capsules) {
      if (cc.capsule.link == 0 && c > 0) continue;
      caps.push_back({cc.capsule.link == 0 ? 0 : static_cast<int>(c), cc.capsule.link, cc.capsule});
      m.capsule_links.push_back(cc.link_name);
    }
  }
  if (caps.empty() || caps.size() > s::kMaxCapsules) {
    throw ConfigError(file + ": safety: the robot has " + std::to_string(caps.size()) +
                      " collision capsules; the format takes 1 to " +
                      std::to_string(s::kMaxCapsules));
  }
  for (const auto& c : caps) {
    const float row[s::kCapsuleColumns] = {
        static_cast<float>(c.chain),   static_cast<float>(c.link),
        static_cast<float>(c.c.a.x()), static_cast<float>(c.c.a.y()),
        static_cast<float>(c.c.a.z()), static_cast<float>(c.c.b.x()),
        static_cast<float>(c.c.b.y()), static_cast<float>(c.c.b.z()),
        static_cast<float>(c.c.radius)};
    m.capsules.insert(m.capsules.end(), row, row + s::kCapsuleColumns);
  }
  // The capsules at the zero pose (every joint at 0), in the root frame.
  std::vector<fw::PlacedCapsule> zero(caps.size());
  for (std::size_t i = 0; i < caps.size(); ++i) {
    fw::Pose<double> f;
    if (caps[i].link > 0) {
      const auto& joints = robot.chains[static_cast<std::size_t>(caps[i].chain)].joints;
      for (int k = 0; k < caps[i].link; ++k)
        f = fw::joint_child_frame(f, joints[static_cast<std::size_t>(k)].origin,
                                  joints[static_cast<std::size_t>(k)].axis, 0.0);
    }
    zero[i] = {f.apply(caps[i].c.a), f.apply(caps[i].c.b), caps[i].c.radius};
  }
  // The pairs: every two capsules, except on one rigid body or neighbouring links (the root
  // counts as link 0 of every chain), and except pairs within the margin at the zero pose.
  for (std::size_t i = 0; i < caps.size(); ++i) {
    for (std::size_t k = i + 1; k < caps.size(); ++k) {
      const Cap& a = caps[i];
      const Cap& b = caps[k];
      const bool same_chain = a.chain == b.chain || a.link == 0 || b.link == 0;
      if (same_chain && std::abs(a.link - b.link) <= 1) {
        ++m.adjacent_pairs;
        continue;
      }
      const fw::PlacedCapsule& p = zero[i];
      const fw::PlacedCapsule& q = zero[k];
      if (fw::capsule_clearance(p.a, p.b, p.radius, q.a, q.b, q.radius) < sc.margin_m) {
        ++m.zero_pose_pairs;
        continue;
      }
      m.pairs.push_back(static_cast<std::uint32_t>(i));
      m.pairs.push_back(static_cast<std::uint32_t>(k));
    }
  }
  // The keep-out sphere against every capsule that moves.
  if (!sc.keepout_centre.empty()) {
    for (const auto& n : sc.keepout_centre) {
      for (std::size_t o = 0; o < config.columns.observed.size(); ++o) {
        if (config.columns.observed[o] == n) m.keepout.push_back(static_cast<std::uint32_t>(o));
      }
    }
    for (std::size_t i = 0; i < caps.size(); ++i) {
      if (caps[i].link == 0) continue;
      m.pairs.push_back(static_cast<std::uint32_t>(i));
      m.pairs.push_back(static_cast<std::uint32_t>(caps.size()));
    }
  }
  if (m.pairs.size() / 2 > s::kMaxPairs) {
    throw ConfigError(file + ": safety: " + std::to_string(m.pairs.size() / 2) +
                      " capsule pairs to check; the format takes " + std::to_string(s::kMaxPairs));
  }
  m.params[s::kMargin] = static_cast<float>(sc.margin_m);
  m.params[s::kKeepoutRadius] = static_cast<float>(sc.keepout_radius_m);
  m.params[s::kGjkIterations] = static_cast<float>(sc.gjk_iterations);
  return m;
}

}  // namespace bbip::host
