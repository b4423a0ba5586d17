#version 330 core
// Lit scene geometry (bridge members, deck slab, water, vehicles).
// Inputs:   location 0 a_position (vec3, m, global)
//           location 1 a_normal   (vec3, unit, global)
//           location 2 a_colour   (vec4: rgb sRGB albedo 0..1, a = specular weight 0..1)
// Uniforms: u_view_projection (mat4, global -> clip)
// Outputs:  v_world_position, v_normal,
//           v_albedo (vec4: rgb linear albedo, sRGB decoded with gamma 2.2; a = specular weight)
// The albedo is decoded here, once per vertex, not per fragment: a member's colour is the
// same at all its vertices, and the deck's colour map varies by a few levels over a
// triangle of a few pixels, so the pictures stay the same while llvmpipe, which at 4x MSAA
// runs the fragment shader for every fragment a triangle covers (hidden ones too), saves
// six of its fifteen exp2/log2 evaluations per fragment.
uniform mat4 u_view_projection;

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_colour;

out vec3 v_world_position;
out vec3 v_normal;
out vec4 v_albedo;

void main() {
  v_world_position = a_position;
  v_normal = a_normal;
  v_albedo = vec4(pow(a_colour.rgb, vec3(2.2)), a_colour.a);
  gl_Position = u_view_projection * vec4(a_position, 1.0);
}
