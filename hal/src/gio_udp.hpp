#pragma once
// UDP through GIO (the socket layer Aravis itself uses), for the GigE simulator's relay and
// the GigE backend's quick liveness probe; big-endian field access for GVCP/GVSP. Internal.

#include <gio/gio.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace lfr::hal::detail {

[[nodiscard]] inline std::uint16_t get_be16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
[[nodiscard]] inline std::uint32_t get_be32(const std::uint8_t* p) noexcept {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         p[3];
}
inline void put_be16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}
inline void put_be32(std::uint8_t* p, std::uint32_t v) noexcept {
  put_be16(p, static_cast<std::uint16_t>(v >> 16));
  put_be16(p + 2, static_cast<std::uint16_t>(v));
}

template <class T>
void unref(T*& object) noexcept {
  if (object != nullptr) {
    g_object_unref(object);
    object = nullptr;
  }
}

// A UDP socket bound to address:port (port 0: any free one), or null. `receive_buffer`: the
// kernel's receive buffer to ask for (0: its default; capped by net.core.rmem_max), so that
// a frame's burst of packets is not dropped before it is read.
[[nodiscard]] GSocket* bound_udp_socket(const std::string& address, std::uint16_t port,
                                        int receive_buffer = 0);
[[nodiscard]] std::uint16_t local_port(GSocket* socket);
// Waits up to `us` for a datagram: its length, or -1 when none came (or the socket failed).
// With us == 0 it only takes one that is already there.
gssize receive_datagram(GSocket* socket, std::uint8_t* buffer, std::size_t size, gint64 us,
                        GSocketAddress** from) noexcept;
// Sends one datagram; a failure is a lost datagram, which UDP's users expect anyway.
void send_datagram(GSocket* socket, GSocketAddress* to, const std::uint8_t* data,
                   std::size_t bytes) noexcept;

// Whether a GigE Vision device answers a register read on its control port within
// `timeout_us`: one try, far quicker than Aravis's own timeouts (5 x 500 ms), so that a
// lost device is noticed, and a returned one found, in well under a second.
[[nodiscard]] bool gvcp_device_answers(const std::string& interface_address,
                                       const std::string& device_address, gint64 timeout_us);

}  // namespace lfr::hal::detail
