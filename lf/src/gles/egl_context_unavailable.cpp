// Built without EGL + GLES 3 (LFR_WITH_GLES=OFF): there is no context to be had, and callers
// fall back to the CPU renderer.
#include "lfr/lf/gles/egl_context.hpp"

namespace lfr::lf {

struct EglContext::Handles {};

expected<EglContext, Error> EglContext::create(const EglContextOptions& /*options*/) {
  return unexpected(Error::gl_unavailable);
}

EglContext::~EglContext() = default;
EglContext::EglContext(EglContext&& other) noexcept = default;
EglContext& EglContext::operator=(EglContext&& other) noexcept = default;

expected<void, Error> EglContext::check_thread() const noexcept {
  return unexpected(Error::wrong_thread);
}

std::string EglContext::describe() const {
  return "no GLES in this build";
}

}  // namespace lfr::lf
