#pragma once
// UDP through GIO (the socket layer Aravis itself uses), for the GigE simulator's relay and
// the GigE backend's quick liveness probe; big-endian field access for GVCP/GVSP. Internal.

#include <gio/gio.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "lfr/platform/byte_order.hpp"

namespace lfr::hal::detail {

using lfr::get_be16;
using lfr::get_be32;
using lfr::put_be16;
using lfr::put_be32;

template <class T>
void unref(T*& object) noexcept {
  if (object != nullptr) {
    g_object_unref(object);
    object = nullptr;
  }
}

// Whether `object` (or null) is an instance of `type`. GLib's G_IS_* macros read the
// instance's class pointer inline, in lfr's own instrumented code; the objects are GLib's,
// made and freed by its uninstrumented allocator, so ThreadSanitizer sees that read race the
// last instrumented write to the recycled memory (CI's TSan stage failed on it). Asking
// GObject's function keeps every access to a GLib object inside GLib.
[[nodiscard]] inline bool is_a(gpointer object, GType type) noexcept {
  return object != nullptr &&
         g_type_check_instance_is_a(static_cast<GTypeInstance*>(object), type) != FALSE;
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

inline constexpr std::uint16_t kGvcpPort = 3956;

// Whether a GigE Vision device answers a register read on its control port, asked `tries`
// times with `timeout_us` for each answer: far quicker than Aravis's own timeouts
// (5 x 500 ms), so that a lost device is noticed, and a returned one found, in well under a
// second.
[[nodiscard]] bool gvcp_device_answers(const std::string& interface_address,
                                       const std::string& device_address, gint64 timeout_us,
                                       int tries);

// The IPv4 address of an inet socket address, as text ("" for anything else).
[[nodiscard]] std::string address_string(GSocketAddress* address);

// The broadcast address of the network interface that has `interface_address`, or
// 255.255.255.255 when it has none (loopback) or is not found.
[[nodiscard]] std::string interface_broadcast(const std::string& interface_address);

// GVCP discovery from `interface_address` to `target` (a broadcast address, or one device's):
// the address from which the device whose serial number or user-defined name is `name`
// answered within `timeout_us`, or nothing.
[[nodiscard]] std::optional<std::string> gvcp_find_device(const std::string& interface_address,
                                                          const std::string& target,
                                                          std::string_view name, gint64 timeout_us);

}  // namespace lfr::hal::detail
