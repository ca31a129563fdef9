#include "renderer.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "gl.h"

namespace lw::render {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read shader '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

GLuint compile(GLenum type, const std::string& source, const std::string& name) {
  GLuint s = glCreateShader(type);
  const char* src = source.c_str();
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error("shader " + name + " does not compile: " + log);
  }
  return s;
}

GLuint program(const std::string& dir, const std::string& name) {
  GLuint vs = compile(GL_VERTEX_SHADER, readText(dir + "/" + name + ".vert"), name + ".vert");
  GLuint fs = compile(GL_FRAGMENT_SHADER, readText(dir + "/" + name + ".frag"), name + ".frag");
  GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("shader program " + name + " does not link");
  return p;
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;
  int texture = -1;
  Eigen::Vector3f colour;
};

GpuMesh upload(const MeshData& m) {
  GpuMesh g;
  g.count = GLsizei(m.indices.size());
  g.texture = m.texture;
  g.colour = m.colour;
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(m.vertices.size() * sizeof(float)), m.vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &g.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(m.indices.size() * sizeof(std::uint32_t)), m.indices.data(), GL_STATIC_DRAW);
  const GLsizei stride = 8 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(6 * sizeof(float)));
  glBindVertexArray(0);
  return g;
}

void release(GpuMesh& g) {
  glDeleteBuffers(1, &g.vbo);
  glDeleteBuffers(1, &g.ebo);
  glDeleteVertexArrays(1, &g.vao);
}

Eigen::Matrix4f toMatrix(const Eigen::Isometry3d& t, const Eigen::Vector3d& scale) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = t.linear() * scale.asDiagonal();
  m.block<3, 1>(0, 3) = t.translation();
  return m.cast<float>();
}

// The transform that maps a unit z-cylinder (height 1, radius 1) onto the segment a-b.
Eigen::Matrix4f segmentMatrix(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  const Eigen::Vector3d d = b - a;
  const double length = d.norm();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (length > 1e-12) t.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d / length).toRotationMatrix();
  t.translation() = 0.5 * (a + b);
  return toMatrix(t, Eigen::Vector3d(radius, radius, std::max(length, 1e-6)));
}
// The ground quad's pose: under the base, turned onto the plane when it is inclined.
Eigen::Isometry3d groundPose(const Scene& scene) {
  Eigen::Isometry3d ground = Eigen::Isometry3d::Identity();
  ground.translation() = Eigen::Vector3d(scene.base_in_world.translation().x(), scene.base_in_world.translation().y(), 0);
  if (!scene.ground.flat()) {
    ground.linear() = scene.ground.rotation();
    ground.translation().z() = scene.ground.heightAt(ground.translation().x(), ground.translation().y());
  }
  return ground;
}

// The planar shadow's projection along the key light onto the ground, 1 mm above it.
Eigen::Matrix4d shadowProjection(const lw::GroundPlane& plane, const Eigen::Vector3d& key_direction) {
  Eigen::Matrix4d project = Eigen::Matrix4d::Identity();  // p -> p - (p.z - h) / d.z * d, d = -key
  const Eigen::Vector3d d = -key_direction;
  const double h = 0.001;
  project(0, 2) = -d.x() / d.z();
  project(1, 2) = -d.y() / d.z();
  project(2, 2) = 0;
  project(0, 3) = h * d.x() / d.z();
  project(1, 3) = h * d.y() / d.z();
  project(2, 3) = h;
  if (!plane.flat()) {  // onto the inclined plane n.p = h: p -> p - (n.p - h) / (n.d) d
    const Eigen::Vector3d n = plane.normal();
    project.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() - d * n.transpose() / n.dot(d);
    project.topRightCorner<3, 1>() = h * d / n.dot(d);
  }
  return project;
}
}  // namespace

struct Renderer::Impl {
  std::vector<GpuMesh> robot, shadow;
  std::vector<VisualInstance> robot_visuals, shadow_visuals;
  std::vector<GLuint> textures;
  GpuMesh unit_cylinder, unit_sphere, ground;
  GLuint mesh_program = 0, flat_program = 0, ground_program = 0;
  GLuint fan_vao = 0, fan_vbo = 0;
  // The reduced-resolution target of setResolutionScale (0 until first used).
  double scale = 1.0;
  GLuint scaled_fbo = 0, scaled_colour = 0, scaled_depth = 0;
  int scaled_w = 0, scaled_h = 0;
  bool fallback = false;
  std::string notice;

  GLint loc(GLuint p, const char* name) const { return glGetUniformLocation(p, name); }

  void drawFlat(const GpuMesh& m, const Eigen::Matrix4f& model, const Eigen::Vector4f& colour) {
    glUniformMatrix4fv(loc(flat_program, "u_model"), 1, GL_FALSE, model.data());
    glUniform4fv(loc(flat_program, "u_colour"), 1, colour.data());
    glBindVertexArray(m.vao);
    glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT, nullptr);
  }

  void drawPolygonFill(const std::vector<Eigen::Vector3d>& poly, const Eigen::Vector4f& colour) {
    if (poly.size() < 3) return;
    std::vector<float> v;
    for (const auto& p : poly) v.insert(v.end(), {float(p.x()), float(p.y()), float(p.z())});
    glBindVertexArray(fan_vao);
    glBindBuffer(GL_ARRAY_BUFFER, fan_vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STREAM_DRAW);
    const Eigen::Matrix4f identity = Eigen::Matrix4f::Identity();
    glUniformMatrix4fv(loc(flat_program, "u_model"), 1, GL_FALSE, identity.data());
    glUniform4fv(loc(flat_program, "u_colour"), 1, colour.data());
    glDrawArrays(GL_TRIANGLE_FAN, 0, GLsizei(poly.size()));
  }

  // A shaft from `from` to `to` with a ball at `to`.
  void drawArrow(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double radius, double ball_radius, const Eigen::Vector4f& colour) {
    drawFlat(unit_cylinder, segmentMatrix(from, to, radius), colour);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = to;
    drawFlat(unit_sphere, toMatrix(t, Eigen::Vector3d::Constant(ball_radius)), colour);
  }
  // Support polygon, CoM, forces, the push, foot targets and the trail (flat program bound).
  void drawOverlays(const SceneOverlays& o);
  // The whole scene into the bound framebuffer's viewport.
  void drawScene(const Scene& scene, const OrbitCamera& camera, int x, int y, int width, int height);
  // Binds the reduced-resolution target, (re)made at width x height.
  void bindScaledTarget(int width, int height);
  void releaseScaledTarget();
  void drawLoop(const std::vector<Eigen::Vector3d>& poly, double radius, const Eigen::Vector4f& colour) {
    for (std::size_t i = 0; i < poly.size(); ++i)
      drawFlat(unit_cylinder, segmentMatrix(poly[i], poly[(i + 1) % poly.size()], radius), colour);
  }
};

Renderer::Renderer(const RobotGeometry& robot, const RobotGeometry& shadow_casters, const std::string& shader_dir)
    : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.mesh_program = program(shader_dir, "mesh");
  r.flat_program = program(shader_dir, "flat");
  r.ground_program = program(shader_dir, "ground");
  for (const auto& m : robot.meshes) r.robot.push_back(upload(m));
  for (const auto& m : shadow_casters.meshes) r.shadow.push_back(upload(m));
  r.robot_visuals = robot.visuals;
  r.shadow_visuals = shadow_casters.visuals;
  r.fallback = robot.fallback;
  r.notice = robot.notice;
  for (const auto& t : robot.textures) {
    GLuint id = 0;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, t.width, t.height, 0, GL_RGB, GL_UNSIGNED_BYTE, t.rgb.data());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    r.textures.push_back(id);
  }
  r.unit_cylinder = upload(cylinderMesh(16));
  r.unit_sphere = upload(sphereMesh(10, 20));
  MeshData quad;
  quad.vertices = {-1, -1, 0, 0, 0, 1, 0, 0, 1, -1, 0, 0, 0, 1, 1, 0, 1, 1, 0, 0, 0, 1, 1, 1, -1, 1, 0, 0, 0, 1, 0, 1};
  quad.indices = {0, 1, 2, 0, 2, 3};
  r.ground = upload(quad);
  glGenVertexArrays(1, &r.fan_vao);
  glBindVertexArray(r.fan_vao);
  glGenBuffers(1, &r.fan_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, r.fan_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glBindVertexArray(0);
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("OpenGL error while setting up the renderer");
}

Renderer::~Renderer() {
  Impl& r = *impl_;
  for (auto& m : r.robot) release(m);
  for (auto& m : r.shadow) release(m);
  release(r.unit_cylinder);
  release(r.unit_sphere);
  release(r.ground);
  if (!r.textures.empty()) glDeleteTextures(GLsizei(r.textures.size()), r.textures.data());
  glDeleteBuffers(1, &r.fan_vbo);
  glDeleteVertexArrays(1, &r.fan_vao);
  glDeleteProgram(r.mesh_program);
  glDeleteProgram(r.flat_program);
  glDeleteProgram(r.ground_program);
  r.releaseScaledTarget();
}

bool Renderer::fallback() const { return impl_->fallback; }
const std::string& Renderer::notice() const { return impl_->notice; }

void Renderer::Impl::drawOverlays(const SceneOverlays& o) {
  Impl& r = *this;
  glUseProgram(r.flat_program);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  const Eigen::Vector4f green(0.0f, 0.62f, 0.45f, 1.0f), red(0.84f, 0.15f, 0.1f, 1.0f);
  const Eigen::Vector4f status = o.com_inside ? green : red;
  glDepthMask(GL_FALSE);
  r.drawPolygonFill(o.support_polygon, Eigen::Vector4f(status.x(), status.y(), status.z(), 0.22f));
  glDepthMask(GL_TRUE);
  // The polygon's edges stay visible through the robot standing on it.
  glDisable(GL_DEPTH_TEST);
  r.drawLoop(o.support_polygon, 0.006, status);
  r.drawLoop(o.support_polygon_margin, 0.004, Eigen::Vector4f(0.9f, 0.6f, 0.0f, 1.0f));
  glEnable(GL_DEPTH_TEST);
  if (o.show_com) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = o.com;
    glDisable(GL_DEPTH_TEST);  // the CoM sits inside the body: always show it
    r.drawFlat(r.unit_sphere, toMatrix(t, Eigen::Vector3d::Constant(0.025)), status);
    glEnable(GL_DEPTH_TEST);
    const Eigen::Vector3d ground_point(o.com.x(), o.com.y(), o.com_ground_z + 0.003);
    for (double z = o.com_ground_z; z < o.com.z() - 0.02; z += 0.04)
      r.drawFlat(r.unit_cylinder, segmentMatrix(Eigen::Vector3d(o.com.x(), o.com.y(), z), Eigen::Vector3d(o.com.x(), o.com.y(), std::min(z + 0.022, o.com.z())), 0.003), status);
    t.translation() = ground_point;
    r.drawFlat(r.unit_cylinder, toMatrix(t, Eigen::Vector3d(0.03, 0.03, 0.002)), status);
  }
  for (const auto& [origin, force] : o.forces)  // 1.5 mm per N: 200 N is 30 cm
    r.drawArrow(origin, origin + force * 0.0015, 0.007, 0.014, Eigen::Vector4f(0.0f, 0.45f, 0.7f, 0.9f));
  if (o.push_force.squaredNorm() > 0) {
    // 0.6 mm per N, ending at the point pushed: a 500 N push is 30 cm long. Drawn over the
    // robot (no depth test): the point pushed is inside the body.
    glDisable(GL_DEPTH_TEST);
    r.drawArrow(o.push_at - o.push_force * 0.0006, o.push_at, 0.014, 0.03, Eigen::Vector4f(0.85f, 0.1f, 0.05f, 0.95f));
    glEnable(GL_DEPTH_TEST);
  }
  if (o.show_goal) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = o.goal + Eigen::Vector3d(0, 0, 0.002);
    const Eigen::Vector4f goal_green(0.1f, 0.6f, 0.2f, 0.9f);
    r.drawFlat(r.unit_cylinder, toMatrix(t, Eigen::Vector3d(0.06, 0.06, 0.003)), goal_green);
    r.drawArrow(o.goal + Eigen::Vector3d(0, 0, 0.01), o.goal + Eigen::Vector3d(0, 0, 0.01) + 0.25 * o.goal_heading, 0.008, 0.016, goal_green);
  }
  for (const auto& target : o.foot_targets) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = target;
    r.drawFlat(r.unit_cylinder, toMatrix(t, Eigen::Vector3d(0.035, 0.035, 0.003)), Eigen::Vector4f(0.8f, 0.47f, 0.65f, 0.85f));
  }
  // At most ~120 segments: every draw call costs tens of microseconds on a software
  // rasteriser, and a 6 s trail at 200 Hz would otherwise be 1,200 of them per frame.
  const std::size_t stride = std::max<std::size_t>(1, o.trail.size() / 120);
  for (std::size_t i = stride; i < o.trail.size() + stride - 1; i += stride) {
    const std::size_t j = std::min(i, o.trail.size() - 1);
    r.drawFlat(r.unit_cylinder, segmentMatrix(o.trail[i - stride], o.trail[j], 0.004), Eigen::Vector4f(0.1f, 0.1f, 0.1f, 0.8f));
  }
}

void Renderer::setResolutionScale(double scale) { impl_->scale = std::clamp(scale, 0.25, 1.0); }
double Renderer::resolutionScale() const { return impl_->scale; }

void Renderer::Impl::releaseScaledTarget() {
  if (!scaled_fbo) return;
  glDeleteFramebuffers(1, &scaled_fbo);
  glDeleteRenderbuffers(1, &scaled_colour);
  glDeleteRenderbuffers(1, &scaled_depth);
  scaled_fbo = scaled_colour = scaled_depth = 0;
  scaled_w = scaled_h = 0;
}

void Renderer::Impl::bindScaledTarget(int width, int height) {
  if (scaled_fbo && (scaled_w != width || scaled_h != height)) releaseScaledTarget();
  if (!scaled_fbo) {
    glGenFramebuffers(1, &scaled_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, scaled_fbo);
    glGenRenderbuffers(1, &scaled_colour);
    glBindRenderbuffer(GL_RENDERBUFFER, scaled_colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, scaled_colour);
    glGenRenderbuffers(1, &scaled_depth);  // the shadow counts its pixels in the stencil
    glBindRenderbuffer(GL_RENDERBUFFER, scaled_depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, scaled_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw std::runtime_error("the reduced-resolution 3D target is incomplete");
    scaled_w = width, scaled_h = height;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, scaled_fbo);
}

void Renderer::draw(const Scene& scene, const OrbitCamera& camera, int x, int y, int width, int height) {
  Impl& r = *impl_;
  const int scaled_w = std::max(1, int(std::lround(width * r.scale))), scaled_h = std::max(1, int(std::lround(height * r.scale)));
  if (r.scale >= 1.0 || (scaled_w == width && scaled_h == height)) {
    r.drawScene(scene, camera, x, y, width, height);
    return;
  }
  GLint target = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
  r.bindScaledTarget(scaled_w, scaled_h);
  r.drawScene(scene, camera, 0, 0, scaled_w, scaled_h);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(target));
  glBlitFramebuffer(0, 0, scaled_w, scaled_h, x, y, x + width, y + height, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(target));
  glViewport(x, y, width, height);
}

void Renderer::Impl::drawScene(const Scene& scene, const OrbitCamera& camera, int x, int y, int width, int height) {
  Impl& r = *this;
  glViewport(x, y, width, height);
  glEnable(GL_SCISSOR_TEST);
  glScissor(x, y, width, height);
  glClearColor(0.93f, 0.94f, 0.96f, 1.0f);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  const Eigen::Matrix4f view_projection = camera.projection(double(width) / std::max(1, height)) * camera.view();
  const Eigen::Vector3f eye = camera.eye().cast<float>();
  const Eigen::Vector3d key_direction = Eigen::Vector3d(0.45, 0.3, 0.85).normalized();  // towards the light
  const Eigen::Vector3f fill_direction = Eigen::Vector3f(-0.6f, -0.5f, 0.4f).normalized();

  // Ground with its grid.
  glUseProgram(r.ground_program);
  glUniformMatrix4fv(r.loc(r.ground_program, "u_view_projection"), 1, GL_FALSE, view_projection.data());
  const Eigen::Isometry3d ground = groundPose(scene);
  const Eigen::Matrix4f ground_model = toMatrix(ground, Eigen::Vector3d(12, 12, 1));
  glUniformMatrix4fv(r.loc(r.ground_program, "u_model"), 1, GL_FALSE, ground_model.data());
  glUniform2f(r.loc(r.ground_program, "u_centre"), float(ground.translation().x()), float(ground.translation().y()));
  glBindVertexArray(r.ground.vao);
  glDrawElements(GL_TRIANGLES, r.ground.count, GL_UNSIGNED_INT, nullptr);

  auto worldOf = [&](const VisualInstance& v) {
    return toMatrix(scene.base_in_world * scene.bodies_in_base[std::size_t(v.body)] * v.body_to_visual, v.scale);
  };

  // Planar shadow of the collision primitives along the key light, each pixel darkened once.
  glUseProgram(r.flat_program);
  glUniformMatrix4fv(r.loc(r.flat_program, "u_view_projection"), 1, GL_FALSE, view_projection.data());
  if (scene.shadow) {
    const Eigen::Matrix4f shadow_matrix = shadowProjection(scene.ground, key_direction).cast<float>();
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_EQUAL, 0, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    for (const auto& v : r.shadow_visuals)
      r.drawFlat(r.shadow[std::size_t(v.mesh)], shadow_matrix * worldOf(v), Eigen::Vector4f(0.1f, 0.11f, 0.13f, 0.32f));
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glDisable(GL_STENCIL_TEST);
  }

  // The robot.
  glUseProgram(r.mesh_program);
  glUniformMatrix4fv(r.loc(r.mesh_program, "u_view_projection"), 1, GL_FALSE, view_projection.data());
  glUniform3fv(r.loc(r.mesh_program, "u_eye"), 1, eye.data());
  const Eigen::Vector3f key = key_direction.cast<float>();
  glUniform3fv(r.loc(r.mesh_program, "u_key_direction"), 1, key.data());
  glUniform3fv(r.loc(r.mesh_program, "u_fill_direction"), 1, fill_direction.data());
  glUniform3fv(r.loc(r.mesh_program, "u_tint"), 1, scene.tint.data());
  glUniform1f(r.loc(r.mesh_program, "u_tint_strength"), scene.tint_strength);
  glUniform1i(r.loc(r.mesh_program, "u_texture"), 0);
  glActiveTexture(GL_TEXTURE0);
  const GLint model_loc = r.loc(r.mesh_program, "u_model"), normal_loc = r.loc(r.mesh_program, "u_normal_matrix");
  const GLint use_texture_loc = r.loc(r.mesh_program, "u_use_texture"), colour_loc = r.loc(r.mesh_program, "u_colour");
  // The meshes are closed, so their back faces are never seen: culling them spares the
  // software rasteriser about half the triangles. A mirrored visual (negative scale) turns
  // its winding round.
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  for (const auto& v : r.robot_visuals) {
    const GpuMesh& m = r.robot[std::size_t(v.mesh)];
    const Eigen::Matrix4f model = worldOf(v);
    const Eigen::Matrix3f normal = model.block<3, 3>(0, 0).inverse().transpose();
    glFrontFace(model.block<3, 3>(0, 0).determinant() < 0 ? GL_CW : GL_CCW);
    glUniformMatrix4fv(model_loc, 1, GL_FALSE, model.data());
    glUniformMatrix3fv(normal_loc, 1, GL_FALSE, normal.data());
    glUniform1i(use_texture_loc, m.texture >= 0);
    glUniform3fv(colour_loc, 1, m.colour.data());
    if (m.texture >= 0) glBindTexture(GL_TEXTURE_2D, r.textures[std::size_t(m.texture)]);
    glBindVertexArray(m.vao);
    glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT, nullptr);
  }
  glFrontFace(GL_CCW);
  glDisable(GL_CULL_FACE);

  // Overlays.
  r.drawOverlays(scene.overlays);
  glDisable(GL_BLEND);
  glBindVertexArray(0);
}

}  // namespace lw::render
