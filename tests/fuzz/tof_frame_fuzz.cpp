// libFuzzer target: the ToF frame parser must refuse any malformed transfer with a reason and
// never crash or read out of bounds; what it accepts must decode. Built by the `fuzz` preset,
// where checksums are not enforced so that mutations reach the checks behind them.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "lfr/hal/tof/tof_decoder.hpp"
#include "lfr/hal/tof/tof_frame.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto frame = lfr::hal::parse_tof_frame(std::span(data, size));
  if (!frame || std::size_t{frame->header.width} * frame->header.height > 4096) {
    return 0;
  }
  lfr::hal::TofDecoderConfig config;
  config.width = frame->header.width;
  config.height = frame->header.height;
  config.intrinsics = {50.0f, 50.0f, 0.5f * config.width, 0.5f * config.height};
  config.distortion.k1 = -0.1f;
  auto decoder = lfr::hal::TofDecoder::create(config);
  if (!decoder) {
    __builtin_trap();  // a frame the parser accepts has a size the decoder accepts
  }
  std::vector<float> depth(std::size_t{config.width} * config.height);
  if (!decoder->decode(*frame, {depth, {}, {}})) {
    __builtin_trap();
  }
  return 0;
}
