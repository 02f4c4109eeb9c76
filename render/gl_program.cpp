// GLSL compile and link with the info log in the error.
#include "render/gl_program.h"

#include "geometry/error.h"

namespace ofs {

namespace {

GLuint compile(GLenum type, const char* src, const std::string& who) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw Error(who + ": shader does not compile: " + log);
  }
  return s;
}

}  // namespace

GLuint link_program(const char* vertex_src, const char* fragment_src, const std::string& who) {
  GLuint v = compile(GL_VERTEX_SHADER, vertex_src, who);
  GLuint f = 0;
  try {
    f = compile(GL_FRAGMENT_SHADER, fragment_src, who);
  } catch (...) {
    glDeleteShader(v);
    throw;
  }
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw Error(who + ": program does not link: " + log);
  }
  return p;
}

}  // namespace ofs
