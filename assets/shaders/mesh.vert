#version 330 core
// Robot meshes: world-space position and normal for Phong lighting.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_projection;
out vec3 v_world;
out vec3 v_normal;
out vec2 v_uv;
void main() {
  vec4 world = u_model * vec4(in_position, 1.0);
  v_world = world.xyz;
  v_normal = normalize(u_normal_matrix * in_normal);
  v_uv = in_uv;
  gl_Position = u_view_projection * world;
}
