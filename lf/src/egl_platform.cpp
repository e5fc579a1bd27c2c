#include "lfr/lf/egl_context.hpp"

namespace lfr::lf {

const char* name(EglPlatform p) noexcept {
  switch (p) {
    case EglPlatform::device:
      return "device";
    case EglPlatform::surfaceless:
      return "surfaceless";
    case EglPlatform::default_display:
      return "default display";
  }
  return "?";
}

}  // namespace lfr::lf
