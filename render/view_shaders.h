// GLSL sources of the viewer's view programs (private to render/view_renderer.cpp): the shaded
// parts (opaque, or a translucent layer of the order-independent X-ray), the lines (feature
// edges), the outline's screen-space quads and the X-ray composite. The vertex stage of the parts is the
// renderer's (render/shaders.h: section plane as gl_ClipDistance[0]).
#pragma once

namespace ofs::view_shaders {

// The renderer's flat shading (the highlighted face only with HIGHLIGHT defined), plus: a closed part's back faces seen
// through the section's cut are its cut face (hatched, unlit: a closed solid's inside is visible only where the plane
// cut it away, and in non-interpenetrating solids nothing else lies there, so the back face's own depth is right for
// it); with OIT defined, a translucent layer of weighted-blended OIT (McGuire & Bavoil 2013, constant weight):
// premultiplied colour summed in o_color, the product of (1 - alpha) in o_reveal.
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
// the depth test against that face.
inline constexpr const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_modelview;
uniform mat4 u_projection;
uniform vec4 u_clip;
uniform float u_toward_eye;
void main() {
  vec4 eye = u_modelview * vec4(a_pos, 1.0);
  gl_ClipDistance[0] = dot(u_clip, eye);
  eye.xyz *= 1.0 - u_toward_eye;
  gl_Position = u_projection * eye;
}
)";

// A silhouette outline as one draw of screen-space quads (a core profile has no wide lines): each
// edge is two triangles whose corners carry the edge's two ends (a_pos this corner's end,
// a_other the other's) and a side (+1 or -1); each corner is moved, in the image, u_half_px
// across the edge to its side and u_half_px beyond its end (square caps), after the lines'
// shift toward the eye. An end behind the eye is not moved.
inline constexpr const char* kOutlineVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_other;
layout(location = 2) in float a_side;
uniform mat4 u_modelview;
uniform mat4 u_projection;
uniform vec4 u_clip;
uniform float u_toward_eye;
uniform vec2 u_viewport;
uniform float u_half_px;
void main() {
  vec4 e0 = u_modelview * vec4(a_pos, 1.0);
  vec4 e1 = u_modelview * vec4(a_other, 1.0);
  gl_ClipDistance[0] = dot(u_clip, e0);
  e0.xyz *= 1.0 - u_toward_eye;
  e1.xyz *= 1.0 - u_toward_eye;
  vec4 c0 = u_projection * e0, c1 = u_projection * e1;
  if (c0.w > 0.0 && c1.w > 0.0) {
    vec2 d = (c1.xy / c1.w - c0.xy / c0.w) * 0.5 * u_viewport;  // pixels, this end to the other
    float len = length(d);
    vec2 along = len > 0.0 ? d / len : vec2(1.0, 0.0);
    vec2 across = vec2(-along.y, along.x) * a_side;
    c0.xy += (across - along) * u_half_px * 2.0 / u_viewport * c0.w;
  }
  gl_Position = c0;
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
