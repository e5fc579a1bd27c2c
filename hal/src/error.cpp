#include "lfr/hal/error.hpp"

namespace lfr::hal {

LFR_DEFINE_ERROR_ENUM(Error, LFR_HAL_ERRORS)

}  // namespace lfr::hal
