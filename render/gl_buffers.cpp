// Vertex arrays for the renderers (render/gl_buffers.h).
#include "render/gl_buffers.h"

namespace ofs {

GLuint indexed_vertex_array(GLuint vbo, GLuint& ibo, const void* indices, std::size_t bytes) {
  GLuint vao = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glGenBuffers(1, &ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(bytes), indices, GL_STATIC_DRAW);
  glBindVertexArray(0);
  return vao;
}

}  // namespace ofs
