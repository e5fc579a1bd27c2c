#pragma once
// How the light-field ray casters (CpuRenderer, GlesRenderer) march and agree: shared by both,
// so that they trace the same rays from the same settings.

namespace lfr::lf {

struct RenderSettings {
  // Ray-march step of `paper` and `fast` as a fraction of the object radius.
  float step = 1.0f / 128.0f;
  // Depth agreement tolerance as a fraction of the object radius.
  float tolerance = 1.0f / 64.0f;
  // A camera whose depth disagrees by more than this many tolerances is discarded.
  float discard_factor = 2.0f;
  // Threads that render a frame together (rows interleaved); the extra threads are started
  // at create() and wait between frames. The CPU renderer's only (a GPU renders in parallel).
  unsigned threads = 1;
  // Whether RenderMode::warp is prepared: its levels' texel tables and the CPU renderer's
  // warp scratch and cache of depth maps (~6 MB with 256x256 maps, whatever the cameras). A
  // renderer prepared without it refuses warp (unsupported_mode); one that never warps,
  // such as GLES's (which warps its depth maps as they are) or the trainer's, is smaller and
  // starts sooner without.
  bool warp = true;
  // Whether the CPU warp shades a pixel where its cameras' warped surfaces agree and lie
  // inside their surfaces from those samples alone (one colour fetch per camera; ~80 % of an
  // object's pixels), or confirms every pixel by probing its cameras' maps as the ray casters
  // do (slower; the reference the shortcut is tested against).
  bool warp_interior = true;
};

}  // namespace lfr::lf
