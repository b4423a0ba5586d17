#version 330 core
// Blinn-Phong shading (J. F. Blinn, "Models of light reflection for computer
// synthesized pictures", SIGGRAPH 1977) with one directional sun, hemisphere
// ambient light and exponential distance haze towards the horizon colour.
// Lighting is done in linear light (sRGB decoded with gamma 2.2, re-encoded at the end).
// Inputs:   v_world_position (vec3, m), v_normal (vec3),
//           v_albedo (vec4: linear albedo, decoded per vertex in mesh.vert; a = specular weight)
// Uniforms: u_camera_position (vec3, m), u_sun_direction (vec3, unit, towards the sun),
//           u_sun_colour, u_sky_ambient, u_ground_ambient (vec3, linear),
//           u_haze_colour (vec3, linear: the sky's horizon colour decoded on the CPU, once
//           per draw instead of per fragment), u_fog_start (float, m, where haze
//           begins), u_fog_distance (float, m, haze scale beyond it; 0 = no haze)
// Output:   o_colour (vec4, sRGB)
uniform vec3 u_camera_position;
uniform vec3 u_sun_direction;
uniform vec3 u_sun_colour;
uniform vec3 u_sky_ambient;
uniform vec3 u_ground_ambient;
uniform vec3 u_haze_colour;
uniform float u_fog_start;
uniform float u_fog_distance;

in vec3 v_world_position;
in vec3 v_normal;
in vec4 v_albedo;

out vec4 o_colour;

void main() {
  vec3 n = normalize(v_normal);
  vec3 to_eye = u_camera_position - v_world_position;
  float distance_to_eye = length(to_eye);
  vec3 v = to_eye / max(distance_to_eye, 1e-6);
  // Open surfaces are seen from both sides: light the side facing the camera.
  if (dot(n, v) < 0.0) n = -n;

  vec3 albedo = v_albedo.rgb;
  vec3 ambient = mix(u_ground_ambient, u_sky_ambient, 0.5 + 0.5 * n.z);
  float diffuse = max(dot(n, u_sun_direction), 0.0);
  vec3 h = normalize(u_sun_direction + v);
  float shininess = 16.0 + 240.0 * v_albedo.a;
  float specular = diffuse > 0.0 ? v_albedo.a * pow(max(dot(n, h), 0.0), shininess) : 0.0;
  vec3 lit = albedo * (ambient + u_sun_colour * diffuse) + u_sun_colour * specular;

  if (u_fog_distance > 0.0) {
    // Quadratic onset: no visible ring where the haze begins.
    float beyond = max(distance_to_eye - u_fog_start, 0.0) / u_fog_distance;
    float haze = 1.0 - exp(-beyond * beyond);
    lit = mix(lit, u_haze_colour, haze);
  }
  o_colour = vec4(pow(clamp(lit, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
