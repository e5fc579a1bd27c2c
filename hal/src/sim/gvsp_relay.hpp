#pragma once
// The simulator's network (see gige_simulator.hpp): forwards GVCP between hosts and a
// GigE Vision device, points the device's stream at itself, and forwards GVSP with packet
// loss, keeping recent packets to answer PACKETRESEND commands. Each host socket's commands
// reach the device from a socket of their own, as on a real network: the device tells its
// controller from other hosts by their address and port (a relay that sent everything from
// one socket would let any host write as the controller). Two threads: control and stream.
// Internal to hal.

#include <gio/gio.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "gige/gio_udp.hpp"
#include "lfr/hal/error.hpp"
#include "lfr/hal/sim/gige_simulator.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal::detail {

// GigE Vision constants used here (GigE Vision 2.x, standard 16-bit block ids).
inline constexpr std::uint16_t kGvcpWriteRegisterCmd = 0x0082;
inline constexpr std::uint16_t kGvcpPacketResendCmd = 0x0040;
inline constexpr std::uint16_t kGvcpPendingAck = 0x0089;
inline constexpr std::uint32_t kRegisterStreamPort = 0x0d00;         // SCP0: host port
inline constexpr std::uint32_t kRegisterStreamDestination = 0x0d18;  // SCDA0: host address
inline constexpr std::uint16_t kGvspStatusResend = 0x0100;           // a resent packet
inline constexpr std::size_t kGvcpHeaderBytes = 8;
inline constexpr std::size_t kGvspHeaderBytes = 8;
inline constexpr std::size_t kMaxPacketBytes = 9216;  // jumbo frames

class GvspRelay {
 public:
  struct Options {
    std::string device_address;  // the relay's own address (GVCP on 3956)
    std::string camera_address;  // the device behind it (GVCP on 3956)
    double loss = 0.0;
    std::uint64_t seed = 1;
    std::size_t cache_packets = 2048;
  };

  static expected<std::unique_ptr<GvspRelay>, Error> create(const Options& options);
  GvspRelay(const GvspRelay&) = delete;
  GvspRelay& operator=(const GvspRelay&) = delete;
  ~GvspRelay();

  void add_to(GigeSimulatorStats& stats) const noexcept;
  [[nodiscard]] std::vector<GvcpWrite> writes() const;

 private:
  // Entries of the write log, [begin, end).
  struct LogRange {
    std::size_t begin = 0;
    std::size_t end = 0;
  };
  // A host socket and the socket its commands reach the device from.
  struct Host {
    GSocketAddress* address = nullptr;  // null: a free entry
    GSocket* forward = nullptr;
    std::uint32_t ip = 0;  // host order
    std::uint16_t port = 0;
    std::uint64_t last_used = 0;
    std::uint16_t pending_id = 0;  // the last command's id, for its answer
    LogRange pending_writes;       // what it wrote, until answered
  };
  static constexpr std::size_t kMaxHosts = 8;
  static constexpr std::size_t kMaxLoggedWrites = 4096;

  struct CachedPacket {
    std::uint16_t block = 0;
    std::uint32_t id = 0;
    std::uint16_t bytes = 0;  // 0: empty slot
    std::array<std::uint8_t, kMaxPacketBytes> data{};
  };

  GvspRelay() = default;
  void control_loop() noexcept;
  void stream_loop() noexcept;
  // The entry for `from` (created, or the least recently used one taken over), or null when
  // no socket could be bound.
  Host* host_for(GSocketAddress* from) noexcept;
  void take_command() noexcept;
  // Passes the camera's answers on this host's socket back to the host.
  void pass_answers(Host& host) noexcept;
  void rewrite_stream_registers(std::uint8_t* packet, std::size_t bytes) noexcept;
  LogRange log_writes(const Host& host, const std::uint8_t* packet, std::size_t bytes);
  void acknowledge(LogRange range);
  void serve_resend(const std::uint8_t* packet, std::size_t bytes) noexcept;
  // Sends a GVSP packet to the host unless the simulated network loses it.
  void send_stream_packet(const std::uint8_t* data, std::size_t bytes) noexcept;

  GSocket* control_ = nullptr;  // device_address:3956, the hosts' GVCP peer
  std::string device_address_;
  GSocket* stream_in_ = nullptr;   // device_address:any, the camera streams here
  GSocket* stream_out_ = nullptr;  // to the host's stream port
  GSocketAddress* camera_gvcp_ = nullptr;
  std::uint32_t relay_ip_ = 0;        // host order
  std::uint16_t stream_in_port_ = 0;  // host order

  std::mutex mutex_;  // guards what follows up to the threads
  GSocketAddress* host_stream_ = nullptr;
  std::uint32_t host_stream_ip_ = 0;
  std::uint16_t host_stream_port_ = 0;
  std::vector<CachedPacket> cache_;
  std::size_t cache_next_ = 0;
  std::mt19937_64 random_;
  std::bernoulli_distribution lose_{0.0};

  // Control thread only.
  std::array<Host, kMaxHosts> hosts_{};
  std::uint64_t commands_ = 0;

  mutable std::mutex log_mutex_;
  std::vector<GvcpWrite> log_;

  std::atomic<std::uint64_t> packets_{0};
  std::atomic<std::uint64_t> lost_{0};
  std::atomic<std::uint64_t> resend_requests_{0};
  std::atomic<std::uint64_t> resent_{0};
  std::atomic<std::uint64_t> unavailable_{0};

  std::atomic<bool> running_{true};
  std::thread control_thread_;
  std::thread stream_thread_;
};

}  // namespace lfr::hal::detail
