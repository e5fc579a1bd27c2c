#include "lfr/hal/gpio/strobe_stamps.hpp"

namespace lfr::hal {

expected<std::unique_ptr<StrobeStamps>, Error> StrobeStamps::create(Duration window) {
  if (window <= Duration::zero()) {
    return unexpected(Error::invalid_configuration);
  }
  return std::unique_ptr<StrobeStamps>(new StrobeStamps(window));
}

bool StrobeStamps::record(const StrobeEvent& strobe) noexcept {
  if (!queue_.try_push(strobe)) {
    stats_.overflow.add();
    return false;
  }
  stats_.recorded.add();
  return true;
}

std::uint32_t StrobeStamps::stamp(Timestamp arrived, std::uint64_t skipped) noexcept {
  for (;;) {
    if (!held_) {
      auto next = queue_.try_pop();
      if (!next) {
        break;
      }
      held_ = *next;
    }
    if (skipped > 0 && held_->time <= arrived) {
      --skipped;  // a lost frame's
      stats_.unclaimed.add();
      held_.reset();
      continue;
    }
    if (held_->time > arrived) {
      break;  // the next exposure's: it waits for its frame
    }
    if (arrived - held_->time > window_) {
      stats_.unclaimed.add();  // its frame never arrived
      held_.reset();
      continue;
    }
    const std::uint32_t id = held_->trigger_id;
    held_.reset();
    stats_.stamped.add();
    return id;
  }
  stats_.unstamped.add();
  return 0;
}

}  // namespace lfr::hal
