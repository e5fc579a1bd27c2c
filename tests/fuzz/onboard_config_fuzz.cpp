// libFuzzer target: the onboard configuration parser (TOML, untrusted) must answer any input
// with a configuration or a one-line error, never crash, read out of bounds or hang; and a
// configuration it accepts must hold only values in range.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "lfr/recog/onboard/onboard_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto c = lfr::recog::parse_onboard_config(text, "fuzz.toml", "/base");
  if (c) {
    const auto& p = c->pipeline;
    if (p.workers < 1 || p.workers > lfr::recog::kMaxPipelineWorkers || p.queue < 1 ||
        p.queue > lfr::recog::kMaxPipelineQueue || p.cpu_count > lfr::recog::kMaxPipelineWorkers ||
        c->light_fields.empty() || c->camera.width < 16 || c->camera.height < 16) {
      std::abort();
    }
  } else if (c.error().empty() || c.error().find('\n') != std::string::npos) {
    std::abort();  // an error is one line for a person
  }
  return 0;
}
