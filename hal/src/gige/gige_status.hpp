#pragma once
// What each ArvBufferStatus means for the frame: delivered (nothing) or dropped, and why.
// Internal to hal.

#include <arv.h>

#include <optional>

#include "lfr/hal/core/frame.hpp"

namespace lfr::hal::detail {

[[nodiscard]] constexpr std::optional<DropReason> drop_reason(ArvBufferStatus status) noexcept {
  switch (status) {
    case ARV_BUFFER_STATUS_SUCCESS:
      return std::nullopt;
    case ARV_BUFFER_STATUS_TIMEOUT:          // packets still missing when time ran out
    case ARV_BUFFER_STATUS_MISSING_PACKETS:  // packets missing, resend gave up
    case ARV_BUFFER_STATUS_ABORTED:          // the stream stopped while it was filling
      return DropReason::incomplete_transfer;
    case ARV_BUFFER_STATUS_SIZE_MISMATCH:  // more data than the buffer holds
      return DropReason::wrong_geometry;
    case ARV_BUFFER_STATUS_WRONG_PACKET_ID:  // a packet id beyond the frame's
    case ARV_BUFFER_STATUS_CLEARED:          // never filled, yet handed back
    case ARV_BUFFER_STATUS_FILLING:          // handed back while filling
    case ARV_BUFFER_STATUS_UNKNOWN:
      return DropReason::protocol_error;
  }
  return DropReason::protocol_error;  // a status newer than this code
}

}  // namespace lfr::hal::detail
