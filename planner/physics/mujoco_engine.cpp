#include "mujoco_engine.h"

#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace lw {
namespace {

// Contact softness and friction: MuJoCo's contacts are soft (a loaded foot creeps, docs/method.md, "Engines");
// elliptic cones with a large impratio are its documented remedy, and a 5 ms time constant
// (at least 2 steps of 1 ms) is as stiff as the default solver takes.
constexpr double kImpRatio = 10;
constexpr double kContactTimeConstant = 0.005;  // s
constexpr double kTorsionalFriction = 0.005, kRollingFriction = 0.0001;

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(17);
  s << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

std::string quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(r).normalized();
  std::ostringstream s;
  s.precision(17);
  s << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  return s.str();
}

std::string inertial(const RobotModel& model, int body) {
  const Eigen::Matrix3d& i = model.body_inertia[std::size_t(body)];
  std::ostringstream s;
  s.precision(17);
  s << "<inertial pos=\"" << vec(model.body_com[std::size_t(body)]) << "\" mass=\"" << model.body_mass[std::size_t(body)]
    << "\" fullinertia=\"" << i(0, 0) << ' ' << i(1, 1) << ' ' << i(2, 2) << ' ' << i(0, 1) << ' ' << i(0, 2) << ' ' << i(1, 2)
    << "\"/>\n";
  return s.str();
}

bool isShankBody(int body) { return body >= 1 && (body - 1) % kJointsPerLeg == 2; }

// The body's collision primitives (the shank's URDF spheres replaced by the foot sphere, as in
// the Bullet model): they touch the ground, never each other.
std::string geoms(const RobotModel& model, int body) {
  std::ostringstream s;
  s.precision(17);
  for (const CollisionPrimitive& prim : model.collisions) {
    if (prim.body != body) continue;
    if (prim.type == CollisionPrimitive::Type::Sphere && isShankBody(body)) continue;
    s << "<geom pos=\"" << vec(prim.body_to_shape.translation()) << "\" quat=\"" << quat(prim.body_to_shape.linear()) << "\" ";
    switch (prim.type) {
      case CollisionPrimitive::Type::Box:
        s << "type=\"box\" size=\"" << vec(prim.box_size / 2) << "\"";
        break;
      case CollisionPrimitive::Type::Cylinder:
        s << "type=\"cylinder\" size=\"" << prim.radius << ' ' << prim.length / 2 << "\"";
        break;
      case CollisionPrimitive::Type::Sphere:
        s << "type=\"sphere\" size=\"" << prim.radius << "\"";
        break;
    }
    s << "/>\n";
  }
  if (isShankBody(body)) {
    const int leg = (body - 1) / kJointsPerLeg;
    s << "<geom name=\"foot_" << kLegNames[leg] << "\" type=\"sphere\" size=\"" << model.foot_radius << "\" pos=\""
      << vec(model.shank_to_foot[std::size_t(leg)].translation()) << "\"/>\n";
  }
  return s.str();
}

void writeLeg(std::ostringstream& s, const RobotModel& model, int leg) {
  for (int k = 0; k < kJointsPerLeg; ++k) {
    const int j = kJointsPerLeg * leg + k, body = 1 + j;
    const JointSpec& joint = model.joints[std::size_t(j)];
    s << "<body name=\"" << model.body_names[std::size_t(body)] << "\" pos=\"" << vec(joint.parent_body_to_joint.translation())
      << "\" quat=\"" << quat(joint.parent_body_to_joint.linear()) << "\">\n";
    s << "<joint name=\"" << joint.name << "\" type=\"hinge\" axis=\"" << vec(joint.axis) << "\" limited=\"false\"/>\n";
    s << inertial(model, body) << geoms(model, body);
  }
  for (int k = 0; k < kJointsPerLeg; ++k) s << "</body>\n";
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// The model compiled from MJCF text in memory, through a one-file virtual file system (nothing
// is written to disk). mjVFS holds its file table inline (megabytes), so it lives on the heap.
mjModel* loadModelFromText(const std::string& xml, char* error, int error_size) {
  struct VfsDeleter {
    void operator()(mjVFS* v) const {
      mj_deleteVFS(v);
      delete v;
    }
  };
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  constexpr const char* kName = "latentwalk.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kName, int(xml.size())) != 0) throw std::runtime_error("MuJoCo could not hold the robot model in memory");
  const int index = mj_findFileVFS(vfs.get(), kName);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  return mj_loadXML(kName, vfs.get(), error, error_size);
}

class MujocoEngine final : public PhysicsEngine {
 public:
  MujocoEngine(const RobotModel& model, const RobotConfig& config, double dt_s, const GroundPlane& ground)
      : PhysicsEngine(config, ground), dt_(dt_s) {
    char error[1024] = "";
    model_.reset(loadModelFromText(mujocoModelXml(model, config, dt_s, ground), error, sizeof error));
    if (!model_) throw std::runtime_error(std::string("MuJoCo refused the robot model: ") + error);
    data_.reset(mj_makeData(model_.get()));
    if (!data_) throw std::runtime_error("MuJoCo could not allocate its data");
    if (model_->nq != 7 + kJoints || model_->nv != 6 + kJoints)
      throw std::runtime_error("the MuJoCo model has " + std::to_string(model_->nv) + " degrees of freedom, not 18");
    for (int leg = 0; leg < kLegs; ++leg) {
      foot_geom_[std::size_t(leg)] = mj_name2id(model_.get(), mjOBJ_GEOM, (std::string("foot_") + kLegNames[leg]).c_str());
      shank_body_[std::size_t(leg)] = mj_name2id(model_.get(), mjOBJ_BODY, model.body_names[std::size_t(1 + kJointsPerLeg * leg + 2)].c_str());
      if (foot_geom_[std::size_t(leg)] < 0 || shank_body_[std::size_t(leg)] < 0) throw std::runtime_error("the MuJoCo model lost a foot");
    }
    floor_geom_ = mj_name2id(model_.get(), mjOBJ_GEOM, "floor");
    Eigen::Isometry3d clear_of_the_ground = Eigen::Isometry3d::Identity();
    clear_of_the_ground.translation().z() = 1.0;
    setState(JointVector::Zero(), clear_of_the_ground);
  }

  PhysicsEngineKind kind() const override { return PhysicsEngineKind::Mujoco; }
  double dt() const override { return dt_; }
  double totalMass() const override {
    double mass = 0;
    for (int b = 1; b < model_->nbody; ++b) mass += model_->body_mass[b];
    return mass;
  }

  void setState(const JointVector& q, const Eigen::Isometry3d& base_in_world) override {
    mj_resetData(model_.get(), data_.get());
    const Eigen::Vector3d p = base_in_world.translation();
    const Eigen::Quaterniond r = Eigen::Quaterniond(base_in_world.linear()).normalized();
    const double pose[7] = {p.x(), p.y(), p.z(), r.w(), r.x(), r.y(), r.z()};
    for (int i = 0; i < 7; ++i) data_->qpos[i] = pose[i];
    for (int j = 0; j < kJoints; ++j) data_->qpos[7 + j] = q[j];
    mj_forward(model_.get(), data_.get());
    clearApplied();
    foot_force_.setZero();
  }
  // xfrc_applied acts at the body's centre of mass; body 1 is the base (body 0 is the world).
  void setBaseForce(const Eigen::Vector3d& force_in_world, const Eigen::Vector3d& torque_in_world) override {
    for (int i = 0; i < 3; ++i) {
      data_->xfrc_applied[6 * 1 + i] = force_in_world[i];  // at body 1's centre of mass, world frame
      data_->xfrc_applied[6 * 1 + 3 + i] = torque_in_world[i];
    }
  }

  MeasuredState state() const override {
    MeasuredState m;
    m.time_s = data_->time;
    joints(m.q, m.qd);
    m.base_in_world.translation() = Eigen::Vector3d(data_->qpos[0], data_->qpos[1], data_->qpos[2]);
    m.base_in_world.linear() = Eigen::Quaterniond(data_->qpos[3], data_->qpos[4], data_->qpos[5], data_->qpos[6]).normalized().toRotationMatrix();
    // A free joint's velocity: linear of the body origin in the world, angular in the body frame.
    m.base_velocity_in_world = Eigen::Vector3d(data_->qvel[0], data_->qvel[1], data_->qvel[2]);
    m.base_angular_velocity_in_world = m.base_in_world.linear() * Eigen::Vector3d(data_->qvel[3], data_->qvel[4], data_->qvel[5]);
    for (int leg = 0; leg < kLegs; ++leg) {
      const double* x = data_->geom_xpos + 3 * foot_geom_[std::size_t(leg)];
      m.feet_in_world.col(leg) = Eigen::Vector3d(x[0], x[1], x[2]);
      const double* r = data_->xmat + 9 * shank_body_[std::size_t(leg)];
      m.shank_rotation_in_world[std::size_t(leg)] << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
    }
    m.foot_force_in_world = foot_force_;
    m.foot_normal_force_n = normalForces(foot_force_);
    return m;
  }

 protected:
  void advance(const JointVector& torque) override {
    for (int j = 0; j < kJoints; ++j) data_->qfrc_applied[6 + j] = torque[j];
    const int diverged_before = data_->warning[mjWARN_BADQACC].number;
    mj_step(model_.get(), data_.get());
    if (data_->warning[mjWARN_BADQACC].number != diverged_before)
      throw std::runtime_error("the MuJoCo simulation diverged (bad accelerations) at t = " + std::to_string(data_->time) + " s");
    // mj_step's positions are those before its integration; the contacts and forces belong there too.
    measureFootForces();
    mj_kinematics(model_.get(), data_.get());
  }
  void joints(JointVector& q, JointVector& qd) const override {
    for (int j = 0; j < kJoints; ++j) {
      q[j] = data_->qpos[7 + j];
      qd[j] = data_->qvel[6 + j];
    }
  }

 private:
  // The ground's force on each foot sphere: every floor contact of the foot's geom, its force
  // (contact frame: normal first) turned into the world; the normal points from geom1 to geom2.
  void measureFootForces() {
    foot_force_.setZero();
    for (int c = 0; c < data_->ncon; ++c) {
      const mjContact& contact = data_->contact[c];
      const int other = contact.geom1 == floor_geom_ ? contact.geom2 : (contact.geom2 == floor_geom_ ? contact.geom1 : -1);
      for (int leg = 0; leg < kLegs; ++leg) {
        if (other != foot_geom_[std::size_t(leg)]) continue;
        mjtNum f[6];
        mj_contactForce(model_.get(), data_.get(), c, f);
        Eigen::Vector3d world = Eigen::Vector3d::Zero();
        for (int k = 0; k < 3; ++k) world += f[k] * Eigen::Vector3d(contact.frame[3 * k], contact.frame[3 * k + 1], contact.frame[3 * k + 2]);
        foot_force_.col(leg) += contact.geom2 == other ? world : Eigen::Vector3d(-world);
      }
    }
  }

  double dt_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  std::array<int, kLegs> foot_geom_{}, shank_body_{};
  int floor_geom_ = -1;
  FootPositions foot_force_ = FootPositions::Zero();
};

}  // namespace

std::string mujocoModelXml(const RobotModel& model, const RobotConfig& config, double dt_s, const GroundPlane& ground) {
  std::ostringstream s;
  s.precision(17);
  s << "<mujoco model=\"latentwalk\">\n<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n<size nconmax=\"400\"/>\n";
  s << "<option timestep=\"" << dt_s << "\" gravity=\"0 0 " << -config.gravity << "\" integrator=\"Euler\" cone=\"elliptic\" impratio=\""
    << kImpRatio << "\"/>\n";
  // Robot geoms collide with the floor only: contype 0, conaffinity 1 against the floor's 1 / 0.
  s << "<default><geom contype=\"0\" conaffinity=\"1\" condim=\"3\" friction=\"" << config.friction_coefficient << ' '
    << kTorsionalFriction << ' ' << kRollingFriction << "\" solref=\"" << kContactTimeConstant << " 1\"/></default>\n";
  const Eigen::Vector3d n = ground.normal();
  s << "<worldbody>\n<geom name=\"floor\" type=\"plane\" size=\"0 0 1\" zaxis=\"" << n.x() << ' ' << n.y() << ' ' << n.z()
    << "\" contype=\"1\" conaffinity=\"0\"/>\n";
  s << "<body name=\"base\">\n<freejoint name=\"floating_base\"/>\n" << inertial(model, 0) << geoms(model, 0);
  for (int leg = 0; leg < kLegs; ++leg) writeLeg(s, model, leg);
  s << "</body>\n</worldbody>\n</mujoco>\n";
  return s.str();
}

std::unique_ptr<PhysicsEngine> makeMujocoEngine(const RobotModel& model, const RobotConfig& config, double dt_s, const GroundPlane& ground) {
  return std::make_unique<MujocoEngine>(model, config, dt_s, ground);
}

}  // namespace lw
