#include "lfr/lf/gles/egl_context.hpp"

namespace lfr::lf {

LFR_DEFINE_NAMED_ENUM(EglPlatform, LFR_LF_EGL_PLATFORMS)

}  // namespace lfr::lf
