#include "robot_model.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

namespace lw {
namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  if (q.norm() < 1e-12) throw RobotModelError("URDF has a zero rotation quaternion");
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

std::string resolvePackageUri(const std::string& uri, const std::string& package_dir, const std::string& urdf_dir) {
  const std::string prefix = "package://";
  if (uri.rfind(prefix, 0) == 0) {
    std::string rest = uri.substr(prefix.size());
    auto slash = rest.find('/');
    if (slash == std::string::npos) throw RobotModelError("malformed package URI '" + uri + "'");
    return package_dir + "/" + rest.substr(slash + 1);
  }
  if (uri.rfind("file://", 0) == 0) return uri.substr(7);
  if (!uri.empty() && uri[0] == '/') return uri;
  return urdf_dir + "/" + uri;
}

int jointIndexFromName(const RobotNaming& naming, const std::string& name) {
  for (int leg = 0; leg < kLegs; ++leg)
    for (int k = 0; k < kJointsPerLeg; ++k)
      if (name == naming.jointName(leg, k)) return kJointsPerLeg * leg + k;
  return -1;
}

Eigen::Vector3d inPlane(const Eigen::Vector3d& v, const Eigen::Vector3d& axis) { return v - v.dot(axis) * axis; }

}  // namespace

std::string jointName(int joint) {
  return std::string(kLegNames[joint / kJointsPerLeg]) + "_" + kJointTypeNames[joint % kJointsPerLeg];
}

namespace {
urdf::ModelInterfaceSharedPtr parseUrdf(const std::string& urdf_path, const std::string& root_link) {
  if (!std::filesystem::is_regular_file(urdf_path)) throw RobotModelError("URDF not found: '" + urdf_path + "'");
  // urdfdom warns on stderr about cosmetic issues (undefined materials); keep errors only.
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
  urdf::ModelInterfaceSharedPtr urdf_model;
  try {
    urdf_model = urdf::parseURDFFile(urdf_path);
  } catch (const std::exception& e) {
    throw RobotModelError("cannot parse URDF '" + urdf_path + "': " + e.what());
  }
  if (!urdf_model) throw RobotModelError("cannot parse URDF '" + urdf_path + "' (malformed XML or URDF)");
  urdf::LinkConstSharedPtr root = urdf_model->getRoot();
  if (!root || root->name != root_link)
    throw RobotModelError("URDF '" + urdf_path + "': root link is '" + (root ? root->name : std::string()) + "', the config's naming.root_link says '" +
                          root_link + "'");
  return urdf_model;
}

// A URDF collision shape as a primitive of its body; nothing for meshes (not used for self-collision).
std::optional<CollisionPrimitive> collisionPrimitive(const urdf::Collision& col, int body, const Eigen::Isometry3d& body_to_link) {
  if (!col.geometry) return std::nullopt;
  CollisionPrimitive prim;
  prim.body = body;
  prim.body_to_shape = body_to_link * toIsometry(col.origin);
  switch (col.geometry->type) {
    case urdf::Geometry::BOX: {
      auto box = std::static_pointer_cast<urdf::Box>(col.geometry);
      prim.type = CollisionPrimitive::Type::Box;
      prim.box_size = Eigen::Vector3d(box->dim.x, box->dim.y, box->dim.z);
      return prim;
    }
    case urdf::Geometry::CYLINDER: {
      auto cyl = std::static_pointer_cast<urdf::Cylinder>(col.geometry);
      prim.type = CollisionPrimitive::Type::Cylinder;
      prim.radius = cyl->radius;
      prim.length = cyl->length;
      return prim;
    }
    case urdf::Geometry::SPHERE: {
      auto sph = std::static_pointer_cast<urdf::Sphere>(col.geometry);
      prim.type = CollisionPrimitive::Type::Sphere;
      prim.radius = sph->radius;
      return prim;
    }
    default:
      return std::nullopt;
  }
}

// The model assembled from the URDF's tree, link by link from the root: links rigidly attached
// (fixed joints) merge into their body; each of the 12 leg joints starts a new body.
struct RobotModelBuilder {
  struct LinkPlace {
    int body;
    Eigen::Isometry3d body_to_link;
  };
  // A link's inertia about its own CoM, already rotated into its body's frame; shifted to the
  // merged CoM once all links of the body are known.
  struct LinkInertia {
    int body;
    double mass;
    Eigen::Vector3d com_in_body;
    Eigen::Matrix3d inertia_in_body;
  };
  RobotModel& model;
  const RobotNaming& naming;
  std::string urdf_path, urdf_dir;
  std::map<std::string, LinkPlace> places;
  std::vector<LinkInertia> link_inertias;
  std::array<bool, kJoints> seen{};
  std::vector<std::pair<urdf::LinkConstSharedPtr, LinkPlace>> stack;

  void addInertial(const urdf::Link& link, const LinkPlace& place) {
    if (!link.inertial || link.inertial->mass <= 0) return;
    const Eigen::Isometry3d body_to_inertial = place.body_to_link * toIsometry(link.inertial->origin);
    const Eigen::Vector3d com = body_to_inertial.translation();
    model.body_mass[place.body] += link.inertial->mass;
    model.body_com[place.body] += link.inertial->mass * com;
    const urdf::Inertial& in = *link.inertial;
    Eigen::Matrix3d inertia;
    inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Matrix3d& r = body_to_inertial.linear();
    link_inertias.push_back({place.body, in.mass, com, r * inertia * r.transpose()});
  }

  void addGeometry(const urdf::Link& link, const LinkPlace& place) {
    for (const auto& col : link.collision_array)
      if (col)
        if (auto prim = collisionPrimitive(*col, place.body, place.body_to_link)) model.collisions.push_back(*prim);
    for (const auto& vis : link.visual_array) {
      if (!vis || !vis->geometry || vis->geometry->type != urdf::Geometry::MESH) continue;
      auto mesh = std::static_pointer_cast<urdf::Mesh>(vis->geometry);
      VisualMesh v;
      v.link = link.name;
      v.body = place.body;
      v.mesh_file = resolvePackageUri(mesh->filename, model.package_dir, urdf_dir);
      v.scale = Eigen::Vector3d(mesh->scale.x, mesh->scale.y, mesh->scale.z);
      v.body_to_visual = place.body_to_link * toIsometry(vis->origin);
      model.visuals.push_back(v);
    }
  }

  void addChild(const urdf::LinkConstSharedPtr& child, const LinkPlace& place) {
    const auto& joint = child->parent_joint;
    if (!joint) throw RobotModelError("URDF link '" + child->name + "' has no parent joint");
    const Eigen::Isometry3d parent_to_joint = place.body_to_link * toIsometry(joint->parent_to_joint_origin_transform);
    if (joint->type == urdf::Joint::FIXED) {
      stack.push_back({child, {place.body, parent_to_joint}});
      return;
    }
    if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS)
      throw RobotModelError("URDF joint '" + joint->name + "' has an unsupported type");
    const int j = jointIndexFromName(naming, joint->name);
    if (j < 0)
      throw RobotModelError("URDF joint '" + joint->name + "' is none of the 12 leg joints the config's naming gives (" + naming.jointName(0, 0) +
                            " ... " + naming.jointName(kLegs - 1, kJointsPerLeg - 1) + ")");
    if (seen[std::size_t(j)]) throw RobotModelError("URDF joint '" + joint->name + "' appears twice");
    if (place.body != RobotModel::parentBody(j))
      throw RobotModelError("URDF joint '" + joint->name + "' is not attached where the leg order HAA -> HFE -> KFE expects");
    JointSpec& spec = model.joints[j];
    spec.name = joint->name;
    spec.parent_body_to_joint = parent_to_joint;
    const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
    if (axis.norm() < 1e-9) throw RobotModelError("URDF joint '" + joint->name + "' has a zero axis");
    spec.axis = axis.normalized();
    if (joint->limits) {
      spec.urdf_lower = joint->limits->lower;
      spec.urdf_upper = joint->limits->upper;
      spec.urdf_effort = joint->limits->effort;
      spec.urdf_velocity = joint->limits->velocity;
    }
    seen[j] = true;
    model.body_names[1 + j] = child->name;
    stack.push_back({child, {1 + j, Eigen::Isometry3d::Identity()}});
  }

  void walkTree(const urdf::LinkConstSharedPtr& root) {
    stack = {{root, {0, Eigen::Isometry3d::Identity()}}};
    while (!stack.empty()) {
      auto [link, place] = stack.back();
      stack.pop_back();
      places[link->name] = place;
      addInertial(*link, place);
      addGeometry(*link, place);
      for (const auto& child : link->child_links) addChild(child, place);
    }
    for (int j = 0; j < kJoints; ++j)
      if (!seen[j])
        throw RobotModelError("URDF '" + urdf_path + "' has no joint " + naming.jointName(j / kJointsPerLeg, j % kJointsPerLeg) + " (slot " +
                              jointName(j) + ")");
  }

  // Masses, CoMs and inertias of the merged bodies (parallel-axis theorem).
  void finishInertias() {
    for (int b = 0; b < kBodies; ++b) {
      if (model.body_mass[b] > 0) model.body_com[b] /= model.body_mass[b];
      model.total_mass += model.body_mass[b];
    }
    if (!(model.total_mass > 1.0)) throw RobotModelError("URDF '" + urdf_path + "' has no usable inertials");
    for (const LinkInertia& link : link_inertias) {
      const Eigen::Vector3d d = link.com_in_body - model.body_com[link.body];
      model.body_inertia[link.body] +=
          link.inertia_in_body + link.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
  }

  // The foot frame on the shank and the closed-form IK geometry of one leg.
  void finishLeg(int leg) {
    const std::string foot = naming.footName(leg);
    auto it = places.find(foot);
    const int shank_body = 1 + kJointsPerLeg * leg + 2;
    if (it == places.end()) throw RobotModelError("URDF '" + urdf_path + "' has no link " + foot);
    if (it->second.body != shank_body) throw RobotModelError("URDF link " + foot + " is not fixed to the shank");
    model.shank_to_foot[leg] = it->second.body_to_link;

    const JointSpec& haa = model.joints[kJointsPerLeg * leg];
    const JointSpec& hfe = model.joints[kJointsPerLeg * leg + 1];
    const JointSpec& kfe = model.joints[kJointsPerLeg * leg + 2];
    LegIkGeometry& g = model.ik[leg];
    g.base_to_haa = haa.parent_body_to_joint;
    g.haa_axis = haa.axis;
    g.hfe_origin = hfe.parent_body_to_joint.translation();
    g.hfe_axis = hfe.parent_body_to_joint.linear() * hfe.axis;
    const Eigen::Isometry3d hip_to_kfe = hfe.parent_body_to_joint * kfe.parent_body_to_joint;
    const Eigen::Vector3d kfe_axis = hip_to_kfe.linear() * kfe.axis;
    g.kfe_axis_sign = kfe_axis.dot(g.hfe_axis) > 0 ? 1.0 : -1.0;
    if (std::abs(std::abs(kfe_axis.dot(g.hfe_axis)) - 1.0) > 1e-9)
      throw RobotModelError("leg " + std::string(kLegNames[leg]) + ": HFE and KFE axes are not parallel");
    if (std::abs(g.haa_axis.dot(g.hfe_axis)) > 1e-9)
      throw RobotModelError("leg " + std::string(kLegNames[leg]) + ": HAA and HFE axes are not perpendicular");
    const Eigen::Vector3d kfe_origin = hip_to_kfe.translation();
    const Eigen::Vector3d foot0 = (hip_to_kfe * model.shank_to_foot[leg]).translation();
    g.lateral_offset = (foot0 - g.hfe_origin).dot(g.hfe_axis);
    g.thigh_in_plane = inPlane(kfe_origin - g.hfe_origin, g.hfe_axis);
    g.shank_in_plane = inPlane(foot0 - kfe_origin, g.hfe_axis);
  }
};

// Practical limits of one leg: the config's, intersected with the URDF's where the URDF is real.
void setPracticalLimits(RobotModel& model, const RobotConfig& config, int leg) {
  const int j0 = kJointsPerLeg * leg;
  const JointSpec& haa = model.joints[std::size_t(j0)];
  // The URDF's HAA limits narrow the config's where they are real (a continuous joint, or one
  // without <limit>, has none).
  const bool urdf_limited = haa.urdf_lower < haa.urdf_upper;
  model.lower_limit[j0] = urdf_limited ? std::max(config.haa_limits[0], haa.urdf_lower) : config.haa_limits[0];
  model.upper_limit[j0] = urdf_limited ? std::min(config.haa_limits[1], haa.urdf_upper) : config.haa_limits[1];
  if (!(model.lower_limit[j0] < model.upper_limit[j0]))
    throw RobotModelError("joint " + haa.name + ": the config's HAA limits and the URDF's do not overlap");
  model.lower_limit[j0 + 1] = config.hfe_limits[0];
  model.upper_limit[j0 + 1] = config.hfe_limits[1];
  const double sign = config.kfeSign(isFrontLeg(leg));
  model.kfe_sign[std::size_t(leg)] = sign;
  model.lower_limit[j0 + 2] = sign > 0 ? config.kfe_magnitude_limits[0] : -config.kfe_magnitude_limits[1];
  model.upper_limit[j0 + 2] = sign > 0 ? config.kfe_magnitude_limits[1] : -config.kfe_magnitude_limits[0];
}
}  // namespace

RobotModel loadRobotModel(const std::string& urdf_path, const std::string& package_dir, const RobotConfig& config) {
  const urdf::ModelInterfaceSharedPtr urdf_model = parseUrdf(urdf_path, config.naming.root_link);
  RobotModel model;
  model.urdf_path = urdf_path;
  model.package_dir = package_dir;
  model.foot_radius = config.foot_radius;
  model.body_names[0] = config.naming.root_link;
  model.body_mass.fill(0);
  for (auto& c : model.body_com) c.setZero();
  for (auto& inertia : model.body_inertia) inertia.setZero();
  RobotModelBuilder builder{model, config.naming, urdf_path, std::filesystem::path(urdf_path).parent_path().string(), {}, {}, {}, {}};
  builder.walkTree(urdf_model->getRoot());
  builder.finishInertias();
  for (int leg = 0; leg < kLegs; ++leg) {
    builder.finishLeg(leg);
    setPracticalLimits(model, config, leg);
  }
  return model;
}

}  // namespace lw
