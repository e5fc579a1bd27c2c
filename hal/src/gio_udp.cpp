#include "gio_udp.hpp"

#include <gio/gnetworking.h>  // SOL_SOCKET, SO_RCVBUF

#include <array>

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

bool gvcp_device_answers(const std::string& interface_address, const std::string& device_address,
                         gint64 timeout_us) {
  constexpr std::uint16_t kReadRegisterCmd = 0x0080;
  constexpr std::uint16_t kReadRegisterAck = 0x0081;
  constexpr std::uint16_t kProbeId = 0x7fe1;
  GSocket* socket = bound_udp_socket(interface_address, 0);
  GSocketAddress* device = g_inet_socket_address_new_from_string(device_address.c_str(), 3956);
  bool answered = false;
  if (socket != nullptr && device != nullptr) {
    // Header: key 0x42, flags 0x01 (acknowledge), command, length, id; then the register
    // address (0x0000, the version register every device has).
    std::array<std::uint8_t, 12> cmd{0x42, 0x01};
    put_be16(cmd.data() + 2, kReadRegisterCmd);
    put_be16(cmd.data() + 4, 4);
    put_be16(cmd.data() + 6, kProbeId);
    send_datagram(socket, device, cmd.data(), cmd.size());
    std::array<std::uint8_t, 64> reply{};
    const gint64 until = g_get_monotonic_time() + timeout_us;
    for (gint64 now = g_get_monotonic_time(); now < until && !answered;
         now = g_get_monotonic_time()) {
      const gssize n = receive_datagram(socket, reply.data(), reply.size(), until - now, nullptr);
      answered = n >= 8 && get_be16(reply.data() + 2) == kReadRegisterAck &&
                 get_be16(reply.data() + 6) == kProbeId;
      if (n < 0 && g_get_monotonic_time() < until) {
        g_usleep(1000);  // an ICMP "port unreachable" surfaces as an error: wait out the rest
      }
    }
  }
  unref(device);
  unref(socket);
  return answered;
}

}  // namespace lfr::hal::detail
