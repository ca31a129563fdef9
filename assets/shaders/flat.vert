#version 330 core
// Overlays and shadows: position only.
layout(location = 0) in vec3 in_position;
uniform mat4 u_model;
uniform mat4 u_view_projection;
void main() { gl_Position = u_view_projection * u_model * vec4(in_position, 1.0); }
