// The camera state machine: the whole table of calls and states, and a full life cycle.
#include "lfr/hal/core/camera_state.hpp"

#include <gtest/gtest.h>

#include <array>
#include <map>
#include <utility>

namespace {

using lfr::hal::CameraCall;
using lfr::hal::CameraState;

TEST(CameraState, EveryCallIsAllowedExactlyWhereTheLifeCycleSays) {
  using S = CameraState;
  using C = CameraCall;
  // (state, call) -> next state; every pair not listed is refused.
  const std::map<std::pair<S, C>, S> allowed = {
      {{S::available, C::acquire}, S::acquired},
      {{S::acquired, C::configure}, S::configured},
      {{S::configured, C::configure}, S::configured},
      {{S::configured, C::start}, S::streaming},
      {{S::streaming, C::pop}, S::streaming},
      {{S::streaming, C::release_frame}, S::streaming},
      {{S::configured, C::release_frame}, S::configured},
      {{S::streaming, C::stop}, S::configured},
      {{S::acquired, C::release}, S::available},
      {{S::configured, C::release}, S::available},
  };
  constexpr std::array states{S::available, S::acquired, S::configured, S::streaming};
  constexpr std::array calls{C::acquire,       C::configure, C::start,  C::pop,
                             C::release_frame, C::stop,      C::release};
  for (const S s : states) {
    for (const C c : calls) {
      const auto next = lfr::hal::transition(s, c);
      const auto it = allowed.find({s, c});
      if (it == allowed.end()) {
        ASSERT_FALSE(next) << name(c) << " in " << name(s);
        EXPECT_EQ(next.error(), lfr::hal::Error::wrong_state);
      } else {
        ASSERT_TRUE(next) << name(c) << " in " << name(s);
        EXPECT_EQ(*next, it->second) << name(c) << " in " << name(s);
      }
    }
  }
}

TEST(CameraState, StreamingCannotBeReleasedOrReconfigured) {
  EXPECT_FALSE(lfr::hal::transition(CameraState::streaming, CameraCall::release));
  EXPECT_FALSE(lfr::hal::transition(CameraState::streaming, CameraCall::configure));
  EXPECT_FALSE(lfr::hal::transition(CameraState::available, CameraCall::start));
}

}  // namespace
