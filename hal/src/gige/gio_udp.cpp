#include "gige/gio_udp.hpp"

#include <gio/gnetworking.h>  // SOL_SOCKET, SO_RCVBUF

#include <ifaddrs.h>
#include <netinet/in.h>

#include <array>
#include <span>

#include "lfr/hal/gige/gvcp_discovery.hpp"

namespace lfr::hal::detail {

GSocket* bound_udp_socket(const std::string& address, std::uint16_t port, int receive_buffer) {
  GError* error = nullptr;
  GSocket* socket =
      g_socket_new(G_SOCKET_FAMILY_IPV4, G_SOCKET_TYPE_DATAGRAM, G_SOCKET_PROTOCOL_UDP, &error);
  if (socket == nullptr) {
    g_clear_error(&error);
    return nullptr;
  }
  if (receive_buffer > 0) {
    g_socket_set_option(socket, SOL_SOCKET, SO_RCVBUF, receive_buffer, nullptr);  // best effort
  }
  GSocketAddress* where = g_inet_socket_address_new_from_string(address.c_str(), port);
  const bool ok = where != nullptr && g_socket_bind(socket, where, FALSE, &error);
  g_clear_error(&error);
  unref(where);
  if (!ok) {
    g_object_unref(socket);
    return nullptr;
  }
  return socket;
}

std::uint16_t local_port(GSocket* socket) {
  GSocketAddress* local = g_socket_get_local_address(socket, nullptr);
  if (local == nullptr) {
    return 0;
  }
  const auto port = g_inet_socket_address_get_port(G_INET_SOCKET_ADDRESS(local));
  g_object_unref(local);
  return port;
}

gssize receive_datagram(GSocket* socket, std::uint8_t* buffer, std::size_t size, gint64 us,
                        GSocketAddress** from) noexcept {
  if (us > 0 && !g_socket_condition_timed_wait(socket, G_IO_IN, us, nullptr, nullptr)) {
    return -1;
  }
  if (us == 0 && (g_socket_condition_check(socket, G_IO_IN) & G_IO_IN) == 0) {
    return -1;
  }
  GError* error = nullptr;
  const gssize n =
      g_socket_receive_from(socket, from, reinterpret_cast<gchar*>(buffer), size, nullptr, &error);
  g_clear_error(&error);
  return n;
}

void send_datagram(GSocket* socket, GSocketAddress* to, const std::uint8_t* data,
                   std::size_t bytes) noexcept {
  GError* error = nullptr;
  g_socket_send_to(socket, to, reinterpret_cast<const gchar*>(data), bytes, nullptr, &error);
  g_clear_error(&error);
}

namespace {

// One GVCP command from `interface_address` to target:3956, sent up to `tries` times, each
// time waiting up to `timeout_us` for an answer that `accept(reply, from)` takes (returns
// true for): whether one did. The commands sent are idempotent, so a repeat is harmless.
template <class Accept>
bool gvcp_exchange(const std::string& interface_address, const std::string& target,
                   std::span<const std::uint8_t> cmd, gint64 timeout_us, int tries,
                   Accept&& accept) {
  GSocket* socket = bound_udp_socket(interface_address, 0);
  GSocketAddress* to = g_inet_socket_address_new_from_string(target.c_str(), kGvcpPort);
  bool accepted = false;
  if (socket != nullptr && to != nullptr) {
    g_socket_set_broadcast(socket, TRUE);   // discovery may go to a broadcast address
    std::array<std::uint8_t, 576> reply{};  // the largest GVCP answer (discovery's 256 + header)
    for (int t = 0; t < tries && !accepted; ++t) {
      send_datagram(socket, to, cmd.data(), cmd.size());
      const gint64 until = g_get_monotonic_time() + timeout_us;
      for (gint64 now = g_get_monotonic_time(); now < until && !accepted;
           now = g_get_monotonic_time()) {
        GSocketAddress* from = nullptr;
        const gssize n = receive_datagram(socket, reply.data(), reply.size(), until - now, &from);
        if (n > 0 && from != nullptr) {
          accepted = accept(
              std::span<const std::uint8_t>(reply.data(), static_cast<std::size_t>(n)), from);
        } else if (n < 0 && g_get_monotonic_time() < until) {
          g_usleep(1000);  // an ICMP "port unreachable" surfaces as an error: wait out the rest
        }
        unref(from);
      }
    }
  }
  unref(to);
  unref(socket);
  return accepted;
}

}  // namespace

bool gvcp_device_answers(const std::string& interface_address, const std::string& device_address,
                         gint64 timeout_us, int tries) {
  constexpr std::uint16_t kReadRegisterCmd = 0x0080;
  constexpr std::uint16_t kReadRegisterAck = 0x0081;
  constexpr std::uint16_t kProbeId = 0x7fe1;
  // Header: key 0x42, flags 0x01 (acknowledge), command, length, id; then the register
  // address (0x0000, the version register every device has).
  std::array<std::uint8_t, 12> cmd{0x42, 0x01};
  put_be16(cmd.data() + 2, kReadRegisterCmd);
  put_be16(cmd.data() + 4, 4);
  put_be16(cmd.data() + 6, kProbeId);
  return gvcp_exchange(interface_address, device_address, cmd, timeout_us, tries,
                       [](std::span<const std::uint8_t> reply, GSocketAddress*) {
                         return reply.size() >= 8 &&
                                get_be16(reply.data() + 2) == kReadRegisterAck &&
                                get_be16(reply.data() + 6) == kProbeId;
                       });
}

std::string address_string(GSocketAddress* address) {
  if (!is_a(address, G_TYPE_INET_SOCKET_ADDRESS)) {
    return {};
  }
  gchar* text =
      g_inet_address_to_string(g_inet_socket_address_get_address(G_INET_SOCKET_ADDRESS(address)));
  std::string s(text);
  g_free(text);
  return s;
}

std::string interface_broadcast(const std::string& interface_address) {
  std::string broadcast = "255.255.255.255";
  GInetAddress* wanted = g_inet_address_new_from_string(interface_address.c_str());
  ifaddrs* list = nullptr;
  if (wanted != nullptr && getifaddrs(&list) == 0) {
    for (const ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
      if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET ||
          (i->ifa_flags & IFF_BROADCAST) == 0 || i->ifa_broadaddr == nullptr) {
        continue;
      }
      GSocketAddress* own = g_socket_address_new_from_native(i->ifa_addr, sizeof(sockaddr_in));
      GSocketAddress* cast =
          g_socket_address_new_from_native(i->ifa_broadaddr, sizeof(sockaddr_in));
      if (own != nullptr && cast != nullptr &&
          g_inet_address_equal(g_inet_socket_address_get_address(G_INET_SOCKET_ADDRESS(own)),
                               wanted)) {
        broadcast = address_string(cast);
      }
      unref(own);
      unref(cast);
    }
    freeifaddrs(list);
  }
  unref(wanted);
  return broadcast;
}

std::optional<std::string> gvcp_find_device(const std::string& interface_address,
                                            const std::string& target, std::string_view name,
                                            gint64 timeout_us) {
  constexpr std::uint16_t kDiscoveryId = 0x7fe2;
  std::optional<std::string> found;
  gvcp_exchange(interface_address, target, gvcp_discovery_cmd(kDiscoveryId), timeout_us, 1,
                [&](std::span<const std::uint8_t> reply, GSocketAddress* from) {
                  const auto device = parse_gvcp_discovery_ack(reply, kDiscoveryId);
                  if (device && gvcp_device_is(*device, name)) {
                    // Where the answer came from, which is where the device can be reached
                    // (its current-IP field may name an address behind a router or a relay).
                    found = address_string(from);
                  }
                  return found.has_value();
                });
  return found;
}

}  // namespace lfr::hal::detail
