#include "lfr/lf/gles/gl_program.hpp"

#include <GLES3/gl3.h>

#include <utility>
#include <vector>

namespace lfr::lf {
namespace {

std::string info_log(GLuint object, bool program) {
  GLint length = 0;
  if (program) {
    glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  } else {
    glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  }
  std::vector<char> log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
  if (program) {
    glGetProgramInfoLog(object, static_cast<GLsizei>(log.size()), nullptr, log.data());
  } else {
    glGetShaderInfoLog(object, static_cast<GLsizei>(log.size()), nullptr, log.data());
  }
  return log.data();
}

expected<GLuint, GlShaderFailure> compile(GLenum type, std::string_view source) {
  const GLuint shader = glCreateShader(type);
  const char* text = source.data();
  const auto length = static_cast<GLint>(source.size());
  glShaderSource(shader, 1, &text, &length);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GlShaderFailure f;
    f.stage = type == GL_VERTEX_SHADER ? "vertex" : "fragment";
    f.log = info_log(shader, false);
    glDeleteShader(shader);
    return unexpected(std::move(f));
  }
  return shader;
}

}  // namespace

expected<GlProgram, GlShaderFailure> GlProgram::create(const EglContext& context,
                                                       std::string_view vertex_source,
                                                       std::string_view fragment_source) {
  if (auto ok = context.check_thread(); !ok) {
    return unexpected(GlShaderFailure{ok.error(), "", "not the context's thread"});
  }
  auto vertex = compile(GL_VERTEX_SHADER, vertex_source);
  if (!vertex) {
    return unexpected(std::move(vertex.error()));
  }
  auto fragment = compile(GL_FRAGMENT_SHADER, fragment_source);
  if (!fragment) {
    glDeleteShader(*vertex);
    return unexpected(std::move(fragment.error()));
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, *vertex);
  glAttachShader(program, *fragment);
  glLinkProgram(program);
  // The program keeps what it needs; the shaders go once it is linked (or not).
  glDeleteShader(*vertex);
  glDeleteShader(*fragment);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GlShaderFailure f;
    f.stage = "link";
    f.log = info_log(program, true);
    glDeleteProgram(program);
    return unexpected(std::move(f));
  }
  return GlProgram(program);
}

GlProgram::~GlProgram() {
  if (id_ != 0) {
    glDeleteProgram(id_);
  }
}

GlProgram::GlProgram(GlProgram&& other) noexcept : id_(std::exchange(other.id_, 0)) {}

GlProgram& GlProgram::operator=(GlProgram&& other) noexcept {
  if (this != &other) {
    if (id_ != 0) {
      glDeleteProgram(id_);
    }
    id_ = std::exchange(other.id_, 0);
  }
  return *this;
}

}  // namespace lfr::lf
