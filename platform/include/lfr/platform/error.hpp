#pragma once
// The platform room's errors.

#include "lfr/platform/named_enum.hpp"

namespace lfr {

#define LFR_PLATFORM_ERRORS(X)                                                 \
  X(capacity_exceeded, "fixed capacity reached; nothing was added")            \
  X(empty, "container is empty; nothing to take")                              \
  X(full, "queue is full; the element was not enqueued")                       \
  X(invalid_argument, "argument outside its documented range")                 \
  X(not_owned, "object or pointer does not belong to this pool or arena")      \
  X(double_release, "object was already released")                             \
  X(out_of_memory, "the initial allocation at create() failed")                \
  X(permission_denied, "the operating system refused the request (privilege)") \
  X(unsupported, "not supported on this system")                               \
  X(system_error, "an operating system call failed")                           \
  X(io_error, "file could not be opened, read or mapped")

LFR_DECLARE_ERROR_ENUM(Error, LFR_PLATFORM_ERRORS);

}  // namespace lfr
