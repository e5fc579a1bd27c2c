#pragma once
// A simulated GigE Vision camera for tests and the HIL runner: Aravis's own fake camera
// (ArvGvFakeCamera, the real GVCP/GVSP protocols over UDP) with its images written by a
// scene source, behind a relay that plays the network: it drops GVSP packets at a given
// ratio and answers the host's packet-resend requests from the packets it has seen.
//
//   backend --GVCP--> relay (device_address:3956) --GVCP--> fake camera (camera_address:3956)
//   backend <--GVSP-- relay (loss, resend cache)  <--GVSP-- fake camera
//
// The relay exists because Aravis 0.8's fake camera ignores PACKETRESEND commands ("Unknown
// command"), so its own gvsp-lost-ratio loses whole frames where a real camera would resend.
// Clients open `device_address()`. Destroying the simulator is a camera unplugged; creating
// it again on the same addresses is the camera coming back.
//
// Not for the real-time path: it allocates, runs threads of its own and of Aravis's.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "lfr/hal/core/frame.hpp"
#include "lfr/hal/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

// Writes frame `index` of the scene into `image` (height rows of width * bpp bytes).
using SceneFill = void (*)(void* context, std::uint64_t index, std::span<std::byte> image,
                           std::uint32_t width, std::uint32_t height, PixelFormat format);

struct GigeSimulatorOptions {
  std::string serial = "LFR-SIM-0";
  std::string camera_address = "127.0.0.1";  // where the fake camera listens
  std::string device_address = "127.0.0.2";  // where the relay listens: what clients open
  double packet_loss = 0.0;                  // fraction of GVSP packets lost, resends included
  std::uint64_t seed = 1;                    // of the loss
  std::size_t resend_cache_packets = 2048;   // packets kept for resending (~ 9 frames of VGA)
  SceneFill scene = nullptr;                 // null: fill_test_pattern
  void* scene_context = nullptr;
};

struct GigeSimulatorStats {
  std::uint64_t frames = 0;               // images the scene filled
  std::uint64_t packets = 0;              // GVSP packets from the fake camera
  std::uint64_t packets_lost = 0;         // of those and of the resent ones, dropped
  std::uint64_t resend_requests = 0;      // PACKETRESEND commands received
  std::uint64_t packets_resent = 0;       // packets sent again
  std::uint64_t packets_unavailable = 0;  // asked for but no longer in the cache
};

// A register write a host sent to the camera (GVCP WRITEREG), as the host wrote it (before
// the relay pointed the stream at itself), in the order the camera received them.
struct GvcpWrite {
  std::uint32_t host_ip = 0;  // host order
  std::uint16_t host_port = 0;
  std::uint32_t address = 0;
  std::uint32_t value = 0;
  bool acknowledged = false;  // the camera answered (it ignores writes from a non-controller)
};

// GigE Vision bootstrap registers that tests look for in the writes.
inline constexpr std::uint32_t kGvcpControlPrivilegeRegister = 0x0a00;  // CCP
inline constexpr std::uint32_t kGvcpStreamPortRegister = 0x0d00;        // SCP0: host port

class GigeSimulator {
 public:
  // Fails with invalid_configuration (a loss outside [0, 1), an empty cache), io_error (an
  // address that cannot be bound: in use, or not local).
  static expected<std::unique_ptr<GigeSimulator>, Error> create(const GigeSimulatorOptions& o);
  GigeSimulator(const GigeSimulator&) = delete;
  GigeSimulator& operator=(const GigeSimulator&) = delete;
  ~GigeSimulator();

  [[nodiscard]] const std::string& device_address() const noexcept;
  [[nodiscard]] GigeSimulatorStats stats() const noexcept;
  // The first 4096 register writes since create(), restarts included.
  [[nodiscard]] std::vector<GvcpWrite> control_writes() const;

  // An edge on the camera's trigger input Line0, wired to the host's trigger output (the
  // GPIO). Aravis's fake camera names Line0 but cannot be driven through it, so the simulator
  // plays the wire: a camera whose host selected Line0 (TriggerMode On) is switched to its
  // software trigger, which this sets; the fake camera samples it every millisecond and
  // exposes once per edge. False when the edge found no camera to expose: not triggered on
  // Line0 (or Software), or the previous edge not yet taken (busy, as a real camera ignores
  // a trigger during its exposure).
  bool pulse() noexcept;

  // The camera power-cycles at once (the network stays): a new fake camera on the same
  // address, with every register at its default, no controller and no stream, before this
  // returns. Hosts that held it see control and stream gone although it answers throughout.
  // Fails with io_error when the new camera cannot be started.
  expected<void, Error> restart();

  struct Impl;

 private:
  explicit GigeSimulator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lfr::hal
