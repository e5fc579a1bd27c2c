#pragma once
// RGBz frames as one object: a colour camera and a depth camera streaming into one pairing
// (FrameSync: by trigger id, else by time) and the depth registered into the colour camera
// (DepthRegistration), so that a consumer pops a colour image with the depth of each of its
// pixels, and releases both with one call.
//
// Both cameras deliver through their callbacks (on their own threads), which feed the pairing
// under one mutex; a frame that finds no partner is handed straight back to its camera and
// counted `unpaired`. Pairs wait in a small ring for pop(), which registers the depth on the
// consumer's thread into a buffer of the assembler's pool and hands the depth frame back to
// its camera at once: only the colour frame stays out until release(). When pairs arrive
// faster than they are popped, the oldest waiting pair is dropped (`pool_exhausted`): the
// consumer wants the freshest. Pairs still waiting at stop() are dropped as `stopped`.
//
// Accounting, end to end (every count read once stopped):
//   each camera: received == completed + sum(dropped)
//   colour camera completed == sync.colour.received (likewise depth)
//   sync.colour.completed == sync.depth.completed == rgbz.received
//   rgbz: received == completed (popped) + sum(dropped)
// Capacity is fixed at create(); nothing allocates after configure().

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "lfr/hal/core/buffer_pool.hpp"
#include "lfr/hal/core/camera.hpp"
#include "lfr/hal/sync/depth_registration.hpp"
#include "lfr/hal/sync/frame_sync.hpp"

namespace lfr::hal {

struct RgbzConfig {
  RigCamera colour;  // its size must be the colour camera's
  RigCamera depth;   // its size must be the depth camera's
  RigExtrinsics extrinsics;
  FrameSyncConfig sync;
  std::size_t frames = 4;  // RGBz frames the consumer may hold at once
  std::size_t ready = 2;   // pairs waiting for pop() before the oldest is dropped
};

struct RgbzFrame {
  Frame colour;                    // the colour camera's frame, out until release()
  FrameInfo depth;                 // the depth frame the depth came from
  std::span<const float> depth_m;  // colour image size, z in the colour camera, 0: none
  RegistrationStats registration;
  std::size_t slot = 0;  // the assembler's depth buffer
};

struct RgbzStats {
  StreamStats frames;  // received: pairs made; completed: popped
  const FrameSyncStats* sync = nullptr;
  // Frames a camera would not take back (release_frame failed): a camera that breaks its
  // contract, or delivered a slot it does not have; each one costs that camera a buffer.
  Counter refused_releases;
};

class RgbzAssembler {
 public:
  // invalid_configuration for a rig DepthRegistration refuses, a bad FrameSync config, or
  // no frames / ready places.
  static expected<std::unique_ptr<RgbzAssembler>, Error> create(Camera& colour, Camera& depth,
                                                                const RgbzConfig& config);
  ~RgbzAssembler();
  RgbzAssembler(const RgbzAssembler&) = delete;
  RgbzAssembler& operator=(const RgbzAssembler&) = delete;

  // Configures both (acquired) cameras to deliver to this assembler. The colour camera's
  // size must be the rig's colour size; the depth camera must deliver depth_m32f at the rig's
  // depth size (invalid_configuration, unsupported_format). Any on_frame in the configs is
  // replaced.
  expected<void, Error> configure(CameraConfig colour, CameraConfig depth);
  // Starts the depth camera, then the colour camera (the one whose frames wait longer).
  expected<void, Error> start();
  // The next RGBz frame within `timeout` (timeout), or pool_exhausted when the consumer holds
  // every RGBz frame already. Frames that waited past sync.max_wait are dropped meanwhile.
  expected<RgbzFrame, Error> pop(Duration timeout);
  // Hands the colour frame back to its camera and the depth buffer to the pool.
  expected<void, Error> release(const RgbzFrame& frame);
  // Stops both cameras, then drops every frame and pair still waiting.
  expected<void, Error> stop();

  [[nodiscard]] const RgbzStats& stats() const noexcept { return stats_; }

 private:
  struct Pair {
    Frame colour;
    Frame depth;
  };

  RgbzAssembler(Camera& colour, Camera& depth, const RgbzConfig& config, FrameSync sync,
                DepthRegistration registration, BufferPool pool);
  static void on_colour(void* self, const Frame& frame);
  static void on_depth(void* self, const Frame& frame);
  void arrived(SyncStream stream, const Frame& frame) noexcept;
  // Hands the pairing's drops back to their cameras; with mutex_ held.
  void give_back(const SyncResult& r) noexcept;
  // Hands one frame back to the camera that delivered it, counting a refusal.
  void hand_back(Camera& camera, const Frame& frame) noexcept;
  // Drops every frame and pair still waiting (the cameras stopped).
  void drain() noexcept;
  void drop_ready_front(DropReason reason) noexcept;
  Camera& camera(SyncStream s) noexcept { return s == SyncStream::colour ? colour_ : depth_; }
  std::vector<Frame>& frames_of(SyncStream s) noexcept {
    return s == SyncStream::colour ? colour_frames_ : depth_frames_;
  }

  Camera& colour_;
  Camera& depth_;
  RgbzConfig config_;
  FrameSync sync_;
  DepthRegistration registration_;
  BufferPool pool_;
  std::mutex mutex_;
  std::condition_variable arrived_cv_;
  // The frames the cameras delivered and the pairing holds, by slot: FrameSync keeps only
  // the description and the slot, the data span lives here. Sized at configure().
  std::vector<Frame> colour_frames_;
  std::vector<Frame> depth_frames_;
  std::vector<Pair> ready_;  // a ring of `config.ready` pairs
  std::size_t ready_head_ = 0;
  std::size_t ready_count_ = 0;
  RgbzStats stats_;
};

}  // namespace lfr::hal
