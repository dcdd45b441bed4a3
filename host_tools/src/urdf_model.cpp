#include "bbip/host/urdf_model.hpp"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <sstream>

#ifndef BBIP_SOURCE_DIR
#error "BBIP_SOURCE_DIR must be defined by the build"
#endif

namespace bbip::host {
namespace {

fw::Pose<double> to_pose(const urdf::Pose& p) {
  // urdfdom stores the rotation as a unit quaternion; convert without any trig.
  double x = p.rotation.x, y = p.rotation.y, z = p.rotation.z, w = p.rotation.w;
  const double n = std::sqrt(x * x + y * y + z * z + w * w);
  x /= n;
  y /= n;
  z /= n;
  w /= n;
  fw::Pose<double> out;
  out.R << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),  //
      2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),       //
      2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);
  out.p << p.position.x, p.position.y, p.position.z;
  return out;
}

bool is_movable(int type) {
  return type == urdf::Joint::REVOLUTE || type == urdf::Joint::CONTINUOUS;
}

// Capsules for the collision elements of `link`, placed by `offset` in chain frame `frame`.
void add_link_capsules(const urdf::Link& link, int frame, const fw::Pose<double>& offset,
                       ChainDescription& out) {
  for (const auto& col : link.collision_array) {
    if (!col || !col->geometry) continue;
    const fw::Pose<double> pose = offset * to_pose(col->origin);
    ChainCapsule cc;
    cc.link_name = link.name;
    cc.capsule.link = frame;
    switch (col->geometry->type) {
      case urdf::Geometry::CYLINDER: {
        const auto& cyl = static_cast<const urdf::Cylinder&>(*col->geometry);
        cc.shape = "cylinder";
        cc.capsule.a = pose.apply(fw::Vec3<double>(0, 0, -cyl.length / 2));
        cc.capsule.b = pose.apply(fw::Vec3<double>(0, 0, cyl.length / 2));
        cc.capsule.radius = cyl.radius;
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& sph = static_cast<const urdf::Sphere&>(*col->geometry);
        cc.shape = "sphere";
        cc.capsule.a = pose.p;
        cc.capsule.b = pose.p;
        cc.capsule.radius = sph.radius;
        break;
      }
      case urdf::Geometry::BOX: {
        // Segment along the longest side, radius = half diagonal of the other two: encloses it.
        const auto& box = static_cast<const urdf::Box&>(*col->geometry);
        const double d[3] = {box.dim.x, box.dim.y, box.dim.z};
        int k = 0;
        if (d[1] > d[k]) k = 1;
        if (d[2] > d[k]) k = 2;
        const int i1 = (k + 1) % 3, i2 = (k + 2) % 3;
        fw::Vec3<double> half = fw::Vec3<double>::Zero();
        half(k) = d[k] / 2;
        cc.shape = "box";
        cc.capsule.a = pose.apply(-half);
        cc.capsule.b = pose.apply(half);
        cc.capsule.radius = std::sqrt(d[i1] * d[i1] + d[i2] * d[i2]) / 2;
        break;
      }
      default:
        out.skipped.push_back(link.name + " (mesh)");
        continue;
    }
    out.capsules.push_back(cc);
  }
}

// `link` and everything hanging off it through fixed joints that are not on the chain path.
void add_fixed_subtree(const urdf::ModelInterface& model, const urdf::Link& link, int frame,
                       const fw::Pose<double>& offset, const std::vector<std::string>& path,
                       ChainDescription& out) {
  add_link_capsules(link, frame, offset, out);
  for (const auto& j : link.child_joints) {
    if (!j || j->type != urdf::Joint::FIXED) continue;
    if (std::find(path.begin(), path.end(), j->child_link_name) != path.end()) continue;
    const auto child = model.getLink(j->child_link_name);
    if (!child) continue;
    add_fixed_subtree(model, *child, frame, offset * to_pose(j->parent_to_joint_origin_transform),
                      path, out);
  }
}

ChainDescription extract_chain(const urdf::ModelInterface& model, const std::string& file,
                               const std::string& root, const std::string& tip) {
  if (!model.getLink(root)) throw UrdfError(file + ": no link named '" + root + "'");
  if (!model.getLink(tip)) throw UrdfError(file + ": no link named '" + tip + "'");
  // Walk up from the tip.
  std::vector<urdf::JointConstSharedPtr> rev_joints;
  std::vector<std::string> path{tip};
  std::string cur = tip;
  for (std::size_t guard = 0; cur != root; ++guard) {
    const auto link = model.getLink(cur);
    if (!link || !link->parent_joint || guard > 10000) {
      throw UrdfError(file + ": link '" + tip + "' is not below '" + root + "'");
    }
    rev_joints.push_back(link->parent_joint);
    cur = link->parent_joint->parent_link_name;
    path.push_back(cur);
  }
  ChainDescription out;
  out.root = root;
  out.tip = tip;
  int frame = 0;
  fw::Pose<double> pending;  // from the current frame to the current link
  add_fixed_subtree(model, *model.getLink(root), frame, pending, path, out);
  for (auto it = rev_joints.rbegin(); it != rev_joints.rend(); ++it) {
    const urdf::Joint& j = **it;
    const fw::Pose<double> origin = pending * to_pose(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::FIXED) {
      pending = origin;
    } else if (is_movable(j.type)) {
      ChainJoint cj;
      cj.name = j.name;
      cj.origin = origin;
      cj.axis << j.axis.x, j.axis.y, j.axis.z;
      const double n = cj.axis.norm();
      if (!(n > 1e-9)) throw UrdfError(file + ": joint '" + j.name + "' has a zero axis");
      cj.axis /= n;
      if (j.type == urdf::Joint::REVOLUTE) {
        if (!j.limits) throw UrdfError(file + ": revolute joint '" + j.name + "' has no limits");
        cj.limit.lower = j.limits->lower;
        cj.limit.upper = j.limits->upper;
      } else {
        cj.limit.lower = -INFINITY;
        cj.limit.upper = INFINITY;
      }
      if (j.limits) {
        cj.limit.velocity = j.limits->velocity;
        cj.limit.effort = j.limits->effort;
      }
      out.joints.push_back(cj);
      ++frame;
      pending = fw::Pose<double>{};
    } else {
      throw UrdfError(file + ": joint '" + j.name +
                      "' on the chain is neither revolute, continuous nor fixed");
    }
    add_fixed_subtree(model, *model.getLink(j.child_link_name), frame, pending, path, out);
  }
  out.tip_pose = pending;
  return out;
}

}  // namespace

std::vector<std::string> ChainDescription::joint_names() const {
  std::vector<std::string> names;
  names.reserve(joints.size());
  for (const auto& j : joints)
    names.push_back(j.name);
  return names;
}

RobotDescription load_robot(const std::filesystem::path& urdf_path,
                            const std::vector<std::pair<std::string, std::string>>& chains) {
  std::ifstream in(urdf_path);
  if (!in) throw UrdfError(urdf_path.string() + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  const auto model = urdf::parseURDF(ss.str());
  if (!model) throw UrdfError(urdf_path.string() + ": not a valid URDF");
  RobotDescription robot;
  robot.name = model->getName();
  robot.source = urdf_path;
  for (const auto& [root, tip] : chains) {
    robot.chains.push_back(extract_chain(*model, urdf_path.string(), root, tip));
  }
  return robot;
}

std::filesystem::path default_robot_urdf() {
  return std::filesystem::path(BBIP_SOURCE_DIR) / "host_tools/robots/bbip_dual_arm/robot.urdf";
}

RobotDescription load_default_robot() {
  return load_robot(default_robot_urdf(), {{"base", "left_gripper"}, {"base", "right_gripper"}});
}

}  // namespace bbip::host
