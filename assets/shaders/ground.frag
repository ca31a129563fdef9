#version 330 core
// A 0.1 m grid with 1 m major lines, fading with distance from the robot.
in vec2 v_xy;
uniform vec2 u_centre;
out vec4 out_colour;
float gridLine(vec2 xy, float spacing, float width) {
  vec2 g = abs(fract(xy / spacing - 0.5) - 0.5) / fwidth(xy / spacing);
  return 1.0 - min(min(g.x, g.y) / width, 1.0);
}
void main() {
  float minor = gridLine(v_xy, 0.1, 1.0);
  float major = gridLine(v_xy, 1.0, 1.5);
  float fade = exp(-0.08 * dot(v_xy - u_centre, v_xy - u_centre));
  vec3 ground = vec3(0.80, 0.81, 0.83);
  vec3 colour = mix(ground, vec3(0.62, 0.64, 0.68), max(minor * 0.6, major) * fade);
  colour = mix(vec3(0.90, 0.91, 0.93), colour, 0.35 + 0.65 * fade);
  out_colour = vec4(colour, 1.0);
}
