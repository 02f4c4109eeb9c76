// Compiling and linking GLSL programs on the current GL context, with errors as ofs::Error.
#pragma once
#include <string>

#include <epoxy/gl.h>

namespace ofs {

// Compiles a vertex and a fragment shader and links them. `who` prefixes the message
// ("renderer: shader does not compile: ..."). Throws ofs::Error with the GL info log.
GLuint link_program(const char* vertex_src, const char* fragment_src, const std::string& who);

}  // namespace ofs
