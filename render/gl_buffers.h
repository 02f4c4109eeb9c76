// Vertex arrays for the renderers: a position buffer (attribute 0, vec3 floats) with an index
// buffer of its own, on the current GL context.
#pragma once
#include <cstddef>

#include <epoxy/gl.h>

namespace ofs {

// A new vertex array over the positions in `vbo` and a new index buffer `ibo` holding `bytes`
// of `indices` (GL_STATIC_DRAW); leaves no vertex array bound. The caller deletes both.
GLuint indexed_vertex_array(GLuint vbo, GLuint& ibo, const void* indices, std::size_t bytes);

}  // namespace ofs
