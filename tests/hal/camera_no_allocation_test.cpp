// What every camera backend shares on its streaming path allocates nothing: the frame
// queue's push and timed pop, the buffer pool, the state machine's checks; and after them
// synchronisation and depth registration.
#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include "lfr/hal/core/buffer_pool.hpp"
#include "lfr/hal/core/camera_state.hpp"
#include "lfr/hal/core/frame_queue.hpp"
#include "lfr/hal/sync/depth_registration.hpp"
#include "lfr/hal/sync/frame_sync.hpp"
#include "lfr/testing/allocation_guard.hpp"

namespace {

TEST(CameraRealTime, QueuePoolAndStateChecksAllocateNothing) {
  auto queue = lfr::hal::FrameQueue::create(4).value();
  auto pool = lfr::hal::BufferPool::create(4, 640 * 480).value();
  const lfr::testing::AllocationGuard guard;
  for (std::uint32_t i = 0; i < 1000; ++i) {
    lfr::hal::Frame f;
    f.slot = pool.acquire().value();
    f.info.sequence = i;
    ASSERT_TRUE(lfr::hal::transition(lfr::hal::CameraState::streaming,
                                     lfr::hal::CameraCall::release_frame));
    ASSERT_TRUE(queue.push(f));
    const auto out = queue.pop(std::chrono::milliseconds(1));
    ASSERT_TRUE(out);
    ASSERT_TRUE(pool.release(out->slot));
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace

TEST(CameraRealTime, SynchronisationAndRegistrationAllocateNothing) {
  auto sync = lfr::hal::FrameSync::create({}).value();
  lfr::hal::RigCamera cam;
  cam.width = 64;
  cam.height = 48;
  cam.intrinsics = {60.0f, 60.0f, 31.5f, 23.5f};
  lfr::hal::RigExtrinsics rig;
  rig.translation = {0.05f, 0.0f, 0.0f};
  const auto reg = lfr::hal::DepthRegistration::create(cam, cam, rig).value();
  std::vector<float> depth(64 * 48, 1.0f);
  std::vector<float> out(64 * 48);
  const lfr::testing::AllocationGuard guard;
  std::uint64_t pairs = 0;
  for (std::uint32_t i = 0; i < 200; ++i) {
    lfr::hal::SyncFrame f;
    f.info.trigger_id = i % 5 == 4 ? 0 : i + 1;  // now and then by time instead
    f.info.host_time = lfr::from_ns(std::int64_t{i} * 33'000'000);
    EXPECT_FALSE(sync.push(lfr::hal::SyncStream::colour, f).paired);  // its depth comes next
    if (i % 7 != 3) {  // a depth frame lost now and then
      pairs += sync.push(lfr::hal::SyncStream::depth, f).paired ? 1 : 0;
    }
    sync.expire();  // what it drops is counted in the stats
    ASSERT_TRUE(reg.register_depth(depth, out));
  }
  sync.flush();
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GT(pairs, 150u);
  EXPECT_TRUE(sync.stats().colour.conserved());
}
