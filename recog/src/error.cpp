#include "lfr/recog/error.hpp"

namespace lfr::recog {

LFR_DEFINE_ERROR_ENUM(Error, LFR_RECOG_ERRORS)

}  // namespace lfr::recog
