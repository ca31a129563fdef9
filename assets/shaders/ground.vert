#version 330 core
// The ground plane z = 0, a large quad; the grid is drawn per fragment.
layout(location = 0) in vec3 in_position;
uniform mat4 u_model;
uniform mat4 u_view_projection;
out vec2 v_xy;
void main() {
  vec4 world = u_model * vec4(in_position, 1.0);
  v_xy = world.xy;
  gl_Position = u_view_projection * world;
}
