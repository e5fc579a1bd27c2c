#pragma once
// The offline tools' camera-parallel loop (acquisition, encoding): every camera's work on a
// set of threads, each taking the next camera free, and the progress reported from the
// calling thread as cameras finish (so that a callback never runs on two threads at once).
// Offline only: it starts threads and allocates.

#include <cstdint>
#include <functional>

namespace lfr::lf::detail {

using CameraProgress = std::function<void(std::uint32_t done, std::uint32_t total)>;

// body(cam) for every cam in [0, cameras), on `threads` threads (0 = one per core, never more
// than there are cameras); progress (if set) after each camera that finishes, with the count
// so far, the last call's count being `cameras`.
void for_each_camera(std::uint32_t cameras, unsigned threads,
                     const std::function<void(std::uint32_t cam)>& body,
                     const CameraProgress& progress);

}  // namespace lfr::lf::detail
