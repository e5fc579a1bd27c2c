#include <cstdio>

#include "lfr/hal/error.hpp"
#include "lfr/lf/error.hpp"
#include "lfr/platform/build_config.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/fixed_vector.hpp"
#include "lfr/platform/spsc_queue.hpp"
#include "lfr/recog/error.hpp"

int main() {
  lfr::FixedVector<int, 2> v;
  const bool filled = v.push_back(1).has_value() && v.push_back(2).has_value();
  const auto overflow = v.push_back(3);
  lfr::SpscQueue<int, 4> q;
  const bool queued = q.try_push(7).has_value() && q.try_pop().value_or(0) == 7;
  if (!filled || overflow.has_value() || !queued) {
    std::puts("lfr consumer: containers misbehave");
    return 1;
  }
  std::printf(
      "lfr consumer ok: lfr %s for %s; overflow says \"%s\"; hal: \"%s\"; lf: \"%s\"; "
      "recog: \"%s\"\n",
      LFR_VERSION_STRING, LFR_TARGET_PROCESSOR, lfr::message(overflow.error()).data(),
      lfr::hal::message(lfr::hal::Error::timeout).data(),
      lfr::lf::message(lfr::lf::Error::bad_magic).data(),
      lfr::recog::message(lfr::recog::Error::no_match).data());
  return 0;
}
