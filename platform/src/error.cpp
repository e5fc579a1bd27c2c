#include "lfr/platform/error.hpp"

namespace lfr {

LFR_DEFINE_ERROR_ENUM(Error, LFR_PLATFORM_ERRORS)

}  // namespace lfr
