#version 330 core
// Key light, fill light and a sky/ground hemisphere ambient; texture or flat colour; an
// optional tint (red for an unstable pose).
in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;
uniform sampler2D u_texture;
uniform bool u_use_texture;
uniform vec3 u_colour;
uniform vec3 u_tint;
uniform float u_tint_strength;
uniform vec3 u_eye;
uniform vec3 u_key_direction;   // towards the key light
uniform vec3 u_fill_direction;  // towards the fill light
out vec4 out_colour;
void main() {
  vec3 n = normalize(v_normal);
  vec3 view = normalize(u_eye - v_world);
  if (dot(n, view) < 0.0) n = -n;
  vec3 base = u_use_texture ? texture(u_texture, v_uv).rgb : u_colour;
  base = mix(base, u_tint, u_tint_strength);
  float key = max(dot(n, u_key_direction), 0.0);
  float fill = max(dot(n, u_fill_direction), 0.0);
  float hemi = 0.5 + 0.5 * n.z;
  vec3 h = normalize(u_key_direction + view);
  float spec = pow(max(dot(n, h), 0.0), 40.0) * 0.25;
  vec3 colour = base * (0.22 + 0.18 * hemi + 0.75 * key + 0.22 * fill) + vec3(spec);
  out_colour = vec4(pow(colour, vec3(1.0 / 1.15)), 1.0);
}
