#pragma once
// A value type that counts its live instances, to prove that a container constructs and
// destroys each element exactly once (reset `live` at the start of a test).

namespace lfr::testing {

struct LiveCounted {
  static inline int live = 0;
  int value;

  explicit LiveCounted(int v = 0) : value(v) { ++live; }
  LiveCounted(const LiveCounted& o) : value(o.value) { ++live; }
  LiveCounted(LiveCounted&& o) noexcept : value(o.value) { ++live; }
  LiveCounted& operator=(const LiveCounted&) = default;
  LiveCounted& operator=(LiveCounted&&) noexcept = default;
  ~LiveCounted() { --live; }
};

}  // namespace lfr::testing
