#include "lfr/lf/error.hpp"

namespace lfr::lf {

LFR_DEFINE_ERROR_ENUM(Error, LFR_LF_ERRORS)

}  // namespace lfr::lf
