#pragma once
// The recognition room's errors: pre-stage, SIFT, matching, pose.

#include "lfr/platform/named_enum.hpp"

namespace lfr::recog {

#define LFR_RECOG_ERRORS(X)                                                      \
  X(invalid_input, "image size, format or content not accepted")                 \
  X(capacity_exceeded, "more items than the capacity fixed at init")             \
  X(deadline_missed, "the frame's deadline passed before the stage finished")    \
  X(no_candidates, "the pre-stage found no candidate class")                     \
  X(no_match, "no pose cluster passed geometric verification")                   \
  X(bad_model_file, "model or database file is malformed or fails its checksum") \
  X(model_mismatch, "model was trained for another configuration")               \
  X(threads_unavailable, "the worker threads could not be started")              \
  X(wrong_state, "not allowed in this state (e.g. a frame submitted before start)")

LFR_DECLARE_ERROR_ENUM(Error, LFR_RECOG_ERRORS);

}  // namespace lfr::recog
