#pragma once
// The hardware abstraction room's errors: cameras, trigger, frames.

#include "lfr/platform/named_enum.hpp"

namespace lfr::hal {

#define LFR_HAL_ERRORS(X)                                                        \
  X(wrong_state, "call not allowed in the device's current state")               \
  X(device_not_found, "no device matches the given address or serial")           \
  X(device_lost, "the device stopped answering (unplugged or link down)")        \
  X(timeout, "nothing arrived within the timeout")                               \
  X(incomplete_frame, "frame transfer ended before the whole image arrived")     \
  X(sequence_gap, "frames were skipped between two received sequence numbers")   \
  X(pool_exhausted, "no free buffer in the frame pool")                          \
  X(invalid_configuration, "size, format, rate or trigger mode not accepted")    \
  X(unsupported_format, "pixel format not supported by this device or path")     \
  X(protocol_error, "the device sent data that breaks its protocol")             \
  X(io_error, "transfer or control request failed")                              \
  X(backend_unavailable, "this backend was not compiled in (see lfr --version)") \
  X(trigger_too_soon, "a trigger sooner than the cameras can take another exposure")

LFR_DECLARE_ERROR_ENUM(Error, LFR_HAL_ERRORS);

}  // namespace lfr::hal
