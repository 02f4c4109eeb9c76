// GLSL sources of the viewer's view programs (private to render/view_renderer.cpp): the shaded
// parts (opaque, or a translucent layer of the order-independent X-ray), the lines (feature
// edges, silhouette outline) and the X-ray composite. The vertex stage of the parts is the
// renderer's (render/shaders.h: section plane as gl_ClipDistance[0]).
#pragma once

namespace ofs::view_shaders {

// The renderer's flat shading (the highlighted face only with HIGHLIGHT defined), plus: a closed part's back faces seen through the section's cut
// are its cut face (hatched, unlit: a closed solid's inside is visible only where the plane cut
// it away, and in non-interpenetrating solids nothing else lies there, so the back face's own
// depth is right for it); with OIT defined, a translucent layer of weighted-blended OIT
// (McGuire & Bavoil 2013, constant weight): premultiplied colour summed in o_color, the
// product of (1 - alpha) in o_reveal.
inline constexpr const char* kShadeFragment = R"(
in vec3 v_eye;
uniform uint u_first_face;
uniform uint u_highlight_face;
uniform vec3 u_color;
uniform float u_tint;
uniform vec3 u_key;
uniform int u_caps;
uniform float u_alpha;
layout(location = 0) out vec4 o_color;
#ifdef OIT
layout(location = 1) out float o_reveal;
#endif
void main() {
  vec3 c;
  if (u_caps == 1 && !gl_FrontFacing) {
    float stripe = mod(gl_FragCoord.x + gl_FragCoord.y, 9.0) < 3.0 ? 0.55 : 0.8;
    c = u_color * stripe;
  } else {
    vec3 n = normalize(cross(dFdx(v_eye), dFdy(v_eye)));
    vec3 to_eye = normalize(-v_eye);
    if (dot(n, to_eye) < 0.0) n = -n;
    float shade = 0.25 + 0.30 * max(dot(n, to_eye), 0.0) + 0.55 * max(dot(n, u_key), 0.0);
    vec3 base = u_color;
#ifdef HIGHLIGHT
    if (u_first_face + uint(gl_PrimitiveID) + 1u == u_highlight_face) base = vec3(1.0, 0.86, 0.1);
    else
#endif
    base = mix(base, vec3(1.0, 0.95, 0.8), u_tint);
    c = min(base * shade, vec3(1.0));
  }
#ifdef OIT
  o_color = vec4(c * u_alpha, u_alpha);
  o_reveal = u_alpha;
#else
  o_color = vec4(c, 1.0);
#endif
}
)";

// Lines over the shaded parts: each vertex moved toward the eye by a small fraction of its
// distance (the image position is unchanged under perspective), so that a line on a face wins
// the depth test against that face; u_offset_px shifts the line in the image (an outline is
// drawn a few times, shifted, as wide lines are not in a core profile).
inline constexpr const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_modelview;
uniform mat4 u_projection;
uniform vec4 u_clip;
uniform float u_toward_eye;
uniform vec2 u_offset_px;
uniform vec2 u_viewport;
void main() {
  vec4 eye = u_modelview * vec4(a_pos, 1.0);
  gl_ClipDistance[0] = dot(u_clip, eye);
  eye.xyz *= 1.0 - u_toward_eye;
  vec4 clip = u_projection * eye;
  clip.xy += 2.0 * u_offset_px / u_viewport * clip.w;
  gl_Position = clip;
}
)";

inline constexpr const char* kLineFragment = R"(#version 330 core
uniform vec4 u_rgba;
layout(location = 0) out vec4 o_color;
void main() { o_color = u_rgba; }
)";

// The X-ray composite: one triangle over the view; the translucent layers' average colour,
// with opacity 1 - reveal, blended over the opaque image.
inline constexpr const char* kCompositeVertex = R"(#version 330 core
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(2.0 * p - 1.0, 0.0, 1.0);
}
)";

inline constexpr const char* kCompositeFragment = R"(#version 330 core
uniform sampler2D u_accum;
uniform sampler2D u_reveal;
layout(location = 0) out vec4 o_color;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  float reveal = texelFetch(u_reveal, p, 0).r;
  if (reveal >= 1.0) discard;
  vec4 acc = texelFetch(u_accum, p, 0);
  o_color = vec4(acc.rgb / max(acc.a, 1e-5), 1.0 - reveal);
}
)";

}  // namespace ofs::view_shaders
