#include "lfr/platform/error.hpp"

namespace lfr::platform {

LFR_DEFINE_ERROR_ENUM(Error, LFR_PLATFORM_ERRORS)

}  // namespace lfr::platform
