// Built without EGL + GLES 3 (LFR_WITH_GLES=OFF): no program can be made.
#include "lfr/lf/gles/gl_program.hpp"

#include <utility>

namespace lfr::lf {

expected<GlProgram, GlShaderFailure> GlProgram::create(const EglContext& /*context*/,
                                                       std::string_view /*vertex_source*/,
                                                       std::string_view /*fragment_source*/) {
  return unexpected(GlShaderFailure{Error::gl_unavailable, "", "no GLES in this build"});
}

GlProgram::~GlProgram() = default;
GlProgram::GlProgram(GlProgram&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
GlProgram& GlProgram::operator=(GlProgram&& other) noexcept {
  id_ = std::exchange(other.id_, 0);
  return *this;
}

}  // namespace lfr::lf
