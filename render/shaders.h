// GLSL sources of the renderer's two programs (private to render/): the item/depth pass and
// the lit colour pass. GLSL 3.30 core so that the 3.3 fallback context runs them too.
#pragma once

namespace ofs::shaders {

// Vertex positions are relative to the part's bounds centre; u_modelview (computed in double
// on the CPU: view * translate(centre + translation)) takes them straight to eye space, so
// floats only ever hold offsets within the part and eye-space coordinates.
inline constexpr const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_modelview;
uniform mat4 u_projection;
uniform vec4 u_clip;  // section plane in eye space: kept where dot(u_clip, eye) >= 0 (GL_CLIP_DISTANCE0 on)
out vec3 v_eye;
invariant gl_Position;  // the same depth in every program built on it (a face drawn again over itself)
void main() {
  vec4 eye = u_modelview * vec4(a_pos, 1.0);
  v_eye = eye.xyz;
  gl_ClipDistance[0] = dot(u_clip, eye);
  gl_Position = u_projection * eye;
}
)";

// item = global face id + 1 (gl_PrimitiveID counts triangles within the part's one draw
// call); depth = linear eye depth -z_eye, interpolated perspective-correctly (exact for a
// planar triangle up to float rounding).
inline constexpr const char* kItemFragment = R"(#version 330 core
in vec3 v_eye;
uniform uint u_first_face;
layout(location = 0) out uint o_item;
layout(location = 1) out float o_depth;
void main() {
  o_item = u_first_face + uint(gl_PrimitiveID) + 1u;
  o_depth = -v_eye.z;
}
)";

// The back-face image's coverage only (Renderer::back with BackItems::Coverage): item 1 where the
// part covers the pixel, the same depth. Without gl_PrimitiveID a software rasterizer keeps its
// vertex reuse (llvmpipe: a quarter of a 10k-triangle part's pass).
inline constexpr const char* kCoverageFragment = R"(#version 330 core
in vec3 v_eye;
layout(location = 0) out uint o_item;
layout(location = 1) out float o_depth;
void main() {
  o_item = 1u;
  o_depth = -v_eye.z;
}
)";

// Flat shading from the screen-space derivatives of the eye position (the face normal):
// ambient, a headlight, and a key light fixed in the world (from above, slightly right and
// front; u_key is its direction in eye space) so that tops, fronts and sides differ.
inline constexpr const char* kColorFragment = R"(#version 330 core
in vec3 v_eye;
uniform uint u_first_face;
uniform uint u_highlight_face;   // global face id + 1, 0 = none
uniform vec3 u_color;
uniform float u_tint;            // 0..1: mix toward a pale highlight (the selected part)
uniform vec3 u_key;              // unit direction toward the key light, eye space
layout(location = 0) out vec4 o_color;
void main() {
  vec3 n = normalize(cross(dFdx(v_eye), dFdy(v_eye)));
  vec3 to_eye = normalize(-v_eye);
  if (dot(n, to_eye) < 0.0) n = -n;  // open meshes: light both sides
  float shade = 0.25 + 0.30 * max(dot(n, to_eye), 0.0) + 0.55 * max(dot(n, u_key), 0.0);
  vec3 base = u_color;
  if (u_first_face + uint(gl_PrimitiveID) + 1u == u_highlight_face) base = vec3(1.0, 0.86, 0.1);
  else base = mix(base, vec3(1.0, 0.95, 0.8), u_tint);  // selected part: paler
  o_color = vec4(min(base * shade, vec3(1.0)), 1.0);
}
)";

}  // namespace ofs::shaders
