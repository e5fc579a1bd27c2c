#include "lfr/hal/gpio/trigger.hpp"

namespace lfr::hal {

expected<TriggerBook, Error> TriggerBook::create(const TriggerConfig& config,
                                                 std::size_t capacity) {
  if (capacity == 0 || config.max_latency.count() <= 0) {
    return unexpected(Error::invalid_configuration);
  }
  TriggerBook book;
  book.max_latency_ = config.max_latency;
  book.lines_.resize(config.strobe_lines.size());
  for (std::size_t i = 0; i < config.strobe_lines.size(); ++i) {
    book.lines_[i].offset = config.strobe_lines[i];
    book.lines_[i].ring.resize(capacity);
  }
  return book;
}

TriggerBook::Line* TriggerBook::find(std::uint32_t offset) noexcept {
  for (Line& l : lines_) {
    if (l.offset == offset) {
      return &l;
    }
  }
  return nullptr;
}

void TriggerBook::miss_front(Line& line) noexcept {
  line.head = (line.head + 1) % line.ring.size();
  --line.count;
  stats_->missed.add();
}

void TriggerBook::fired(std::uint32_t id, Timestamp time) noexcept {
  stats_->fired.add();
  for (Line& l : lines_) {
    if (l.count == l.ring.size()) {
      miss_front(l);  // so many unanswered that the oldest cannot be waiting still
    }
    l.ring[(l.head + l.count) % l.ring.size()] = {id, time};
    ++l.count;
  }
}

void TriggerBook::strobe(StrobeEvent& event) noexcept {
  stats_->strobes.add();
  event.trigger_id = 0;
  Line* l = find(event.line);
  if (l != nullptr) {
    // The oldest trigger this strobe can answer; older ones went unanswered. A strobe
    // before its trigger (clock skew of less than the pulse) still answers it.
    while (l->count > 0) {
      const Pending& p = l->ring[l->head];
      if (event.time - p.time > max_latency_) {
        miss_front(*l);
        continue;
      }
      if (p.time - event.time <= max_latency_) {
        event.trigger_id = p.id;
        l->head = (l->head + 1) % l->ring.size();
        --l->count;
      }
      break;
    }
  }
  if (event.trigger_id == 0) {
    stats_->unexpected.add();
  }
}

void TriggerBook::expire(Timestamp now) noexcept {
  for (Line& l : lines_) {
    while (l.count > 0 && now - l.ring[l.head].time > max_latency_) {
      miss_front(l);
    }
  }
}

std::uint32_t TriggerBook::next_sequence(std::uint32_t line) noexcept {
  Line* l = find(line);
  return l != nullptr ? ++l->sequence : 0;
}

}  // namespace lfr::hal
