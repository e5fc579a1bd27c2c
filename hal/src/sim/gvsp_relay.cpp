#include "sim/gvsp_relay.hpp"

#include <algorithm>

#include "gige/gio_udp.hpp"

namespace lfr::hal::detail {
namespace {

constexpr gint64 kPollMicroseconds = 20'000;  // how often a thread checks for shutdown
constexpr gint kPollMilliseconds = 20;
constexpr int kStreamReceiveBuffer = 4 << 20;  // a few frames' burst of packets

}  // namespace

expected<std::unique_ptr<GvspRelay>, Error> GvspRelay::create(const Options& options) {
  if (!(options.loss >= 0.0 && options.loss < 1.0) || options.cache_packets == 0) {
    return unexpected(Error::invalid_configuration);
  }
  GInetAddress* relay = g_inet_address_new_from_string(options.device_address.c_str());
  if (relay == nullptr || g_inet_address_get_family(relay) != G_SOCKET_FAMILY_IPV4) {
    if (relay != nullptr) {
      g_object_unref(relay);
    }
    return unexpected(Error::invalid_configuration);
  }
  const std::uint32_t ip = get_be32(g_inet_address_to_bytes(relay));  // network order bytes
  g_object_unref(relay);

  std::unique_ptr<GvspRelay> r(new GvspRelay());
  r->relay_ip_ = ip;
  r->control_ = bound_udp_socket(options.device_address, kGvcpPort);
  r->device_address_ = options.device_address;
  r->log_.reserve(kMaxLoggedWrites);
  r->stream_in_ = bound_udp_socket(options.device_address, 0, kStreamReceiveBuffer);
  r->stream_out_ = bound_udp_socket(options.device_address, 0);
  r->camera_gvcp_ =
      g_inet_socket_address_new_from_string(options.camera_address.c_str(), kGvcpPort);
  if (r->control_ == nullptr || r->stream_in_ == nullptr || r->stream_out_ == nullptr ||
      r->camera_gvcp_ == nullptr) {
    return unexpected(Error::io_error);
  }
  r->stream_in_port_ = local_port(r->stream_in_);
  r->cache_.resize(options.cache_packets);
  r->random_.seed(options.seed);
  r->lose_ = std::bernoulli_distribution(options.loss);
  GvspRelay* self = r.get();
  r->control_thread_ = std::thread([self] { self->control_loop(); });
  r->stream_thread_ = std::thread([self] { self->stream_loop(); });
  return r;
}

GvspRelay::~GvspRelay() {
  running_.store(false);
  if (control_thread_.joinable()) {
    control_thread_.join();
  }
  if (stream_thread_.joinable()) {
    stream_thread_.join();
  }
  unref(control_);
  for (Host& h : hosts_) {
    unref(h.address);
    unref(h.forward);
  }
  unref(stream_in_);
  unref(stream_out_);
  unref(camera_gvcp_);
  unref(host_stream_);
}

void GvspRelay::add_to(GigeSimulatorStats& stats) const noexcept {
  stats.packets += packets_.load();
  stats.packets_lost += lost_.load();
  stats.resend_requests += resend_requests_.load();
  stats.packets_resent += resent_.load();
  stats.packets_unavailable += unavailable_.load();
}

std::vector<GvcpWrite> GvspRelay::writes() const {
  const std::lock_guard lock(log_mutex_);
  return log_;
}

GvspRelay::Host* GvspRelay::host_for(GSocketAddress* from) noexcept {
  if (!detail::is_a(from, G_TYPE_INET_SOCKET_ADDRESS)) {
    return nullptr;
  }
  auto* inet = G_INET_SOCKET_ADDRESS(from);
  GInetAddress* ip_address = g_inet_socket_address_get_address(inet);
  if (g_inet_address_get_family(ip_address) != G_SOCKET_FAMILY_IPV4) {
    return nullptr;
  }
  const std::uint32_t ip = get_be32(g_inet_address_to_bytes(ip_address));
  const std::uint16_t port = g_inet_socket_address_get_port(inet);
  ++commands_;
  Host* victim = nullptr;  // a free entry, else the least recently used
  for (Host& h : hosts_) {
    if (h.address != nullptr && h.ip == ip && h.port == port) {
      h.last_used = commands_;
      return &h;
    }
    if (victim == nullptr ||
        (victim->address != nullptr && (h.address == nullptr || h.last_used < victim->last_used))) {
      victim = &h;
    }
  }
  GSocket* forward = bound_udp_socket(device_address_, 0);
  if (forward == nullptr) {
    return nullptr;
  }
  unref(victim->address);
  unref(victim->forward);
  victim->address = G_SOCKET_ADDRESS(g_object_ref(from));
  victim->forward = forward;
  victim->ip = ip;
  victim->port = port;
  victim->last_used = commands_;
  return victim;
}

GvspRelay::LogRange GvspRelay::log_writes(const Host& host, const std::uint8_t* packet,
                                          std::size_t bytes) {
  const std::lock_guard lock(log_mutex_);
  LogRange range{log_.size(), log_.size()};
  for (std::size_t at = kGvcpHeaderBytes; at + 8 <= bytes && log_.size() < kMaxLoggedWrites;
       at += 8) {
    log_.push_back({.host_ip = host.ip,
                    .host_port = host.port,
                    .address = get_be32(packet + at),
                    .value = get_be32(packet + at + 4),
                    .acknowledged = false});
  }
  range.end = log_.size();
  return range;
}

void GvspRelay::acknowledge(LogRange range) {
  const std::lock_guard lock(log_mutex_);
  for (std::size_t i = range.begin; i < range.end && i < log_.size(); ++i) {
    log_[i].acknowledged = true;
  }
}

void GvspRelay::rewrite_stream_registers(std::uint8_t* packet, std::size_t bytes) noexcept {
  // WRITEREG carries (address, value) pairs; the host's stream destination is noted and the
  // camera is told to stream to the relay instead.
  const std::lock_guard lock(mutex_);
  bool changed = false;
  for (std::size_t at = kGvcpHeaderBytes; at + 8 <= bytes; at += 8) {
    const std::uint32_t address = get_be32(packet + at);
    const std::uint32_t value = get_be32(packet + at + 4);
    if (address == kRegisterStreamDestination) {
      host_stream_ip_ = value;
      put_be32(packet + at + 4, relay_ip_);
      changed = true;
    } else if (address == kRegisterStreamPort) {
      host_stream_port_ = static_cast<std::uint16_t>(value & 0xffffU);
      put_be32(packet + at + 4, (value & 0xffff0000U) | stream_in_port_);
      changed = true;
    }
  }
  if (changed && host_stream_ip_ != 0 && host_stream_port_ != 0) {
    std::uint8_t ip[4];
    put_be32(ip, host_stream_ip_);
    GInetAddress* address = g_inet_address_new_from_bytes(ip, G_SOCKET_FAMILY_IPV4);
    unref(host_stream_);
    host_stream_ = g_inet_socket_address_new(address, host_stream_port_);
    g_object_unref(address);
  }
}

void GvspRelay::control_loop() noexcept {
  // One thread for every host: commands from control_, answers from each host's forward
  // socket, whichever comes first. A command the camera does not answer (a write from a host
  // that does not control it) holds up no one, as on a real network; nor do resend requests
  // wait behind other hosts' commands.
  std::array<GPollFD, kMaxHosts + 1> fds{};
  std::array<Host*, kMaxHosts + 1> owner{};
  while (running_.load()) {
    std::size_t n = 0;
    fds[n] = {g_socket_get_fd(control_), G_IO_IN, 0};
    owner[n++] = nullptr;
    for (Host& h : hosts_) {
      if (h.address != nullptr) {
        fds[n] = {g_socket_get_fd(h.forward), G_IO_IN, 0};
        owner[n++] = &h;
      }
    }
    if (g_poll(fds.data(), static_cast<guint>(n), kPollMilliseconds) <= 0) {
      continue;
    }
    for (std::size_t i = 1; i < n; ++i) {
      if ((fds[i].revents & G_IO_IN) != 0) {
        pass_answers(*owner[i]);
      }
    }
    if ((fds[0].revents & G_IO_IN) != 0) {
      take_command();
    }
  }
}

void GvspRelay::take_command() noexcept {
  std::array<std::uint8_t, 1500> packet{};
  GSocketAddress* host = nullptr;
  const gssize n = receive_datagram(control_, packet.data(), packet.size(), 0, &host);
  if (n < static_cast<gssize>(kGvcpHeaderBytes)) {
    unref(host);
    return;
  }
  const auto bytes = static_cast<std::size_t>(n);
  const std::uint16_t command = get_be16(packet.data() + 2);
  if (command == kGvcpPacketResendCmd) {
    serve_resend(packet.data(), bytes);  // no acknowledge: the packets are the answer
    unref(host);
    return;
  }
  Host* from = host_for(host);
  unref(host);
  if (from == nullptr) {
    return;
  }
  from->pending_id = get_be16(packet.data() + 6);
  from->pending_writes = {};
  if (command == kGvcpWriteRegisterCmd) {
    // The host's view of the registers, logged before the stream registers are rewritten.
    from->pending_writes = log_writes(*from, packet.data(), bytes);
    rewrite_stream_registers(packet.data(), bytes);
  }
  send_datagram(from->forward, camera_gvcp_, packet.data(), bytes);
}

void GvspRelay::pass_answers(Host& host) noexcept {
  std::array<std::uint8_t, 1500> reply{};
  for (;;) {
    const gssize m = receive_datagram(host.forward, reply.data(), reply.size(), 0, nullptr);
    if (m < 0) {
      return;
    }
    if (m < static_cast<gssize>(kGvcpHeaderBytes)) {
      continue;
    }
    // The final answer (a device may send PENDING_ACK first) to the write last asked: noted
    // before the host has it, so that what the host does next finds it in the log.
    if (get_be16(reply.data() + 6) == host.pending_id &&
        get_be16(reply.data() + 2) != kGvcpPendingAck) {
      acknowledge(host.pending_writes);
      host.pending_writes = {};
    }
    send_datagram(control_, host.address, reply.data(), static_cast<std::size_t>(m));
  }
}

void GvspRelay::send_stream_packet(const std::uint8_t* data, std::size_t bytes) noexcept {
  GSocketAddress* to = nullptr;
  {
    const std::lock_guard lock(mutex_);
    if (host_stream_ == nullptr) {
      return;
    }
    if (lose_(random_)) {
      lost_.fetch_add(1);
      return;
    }
    to = G_SOCKET_ADDRESS(g_object_ref(host_stream_));
  }
  send_datagram(stream_out_, to, data, bytes);
  g_object_unref(to);
}

void GvspRelay::stream_loop() noexcept {
  std::array<std::uint8_t, kMaxPacketBytes> packet{};
  while (running_.load()) {
    const gssize n =
        receive_datagram(stream_in_, packet.data(), packet.size(), kPollMicroseconds, nullptr);
    if (n < static_cast<gssize>(kGvspHeaderBytes)) {
      continue;
    }
    const auto bytes = static_cast<std::size_t>(n);
    packets_.fetch_add(1);
    // Standard ids only: a packet with the extended-id flag is forwarded but not cached.
    if ((packet[4] & 0x80U) == 0) {
      const std::lock_guard lock(mutex_);
      CachedPacket& slot = cache_[cache_next_];
      cache_next_ = (cache_next_ + 1) % cache_.size();
      slot.block = get_be16(packet.data() + 2);
      slot.id = get_be32(packet.data() + 4) & 0xffffffU;
      slot.bytes = static_cast<std::uint16_t>(bytes);
      std::copy_n(packet.data(), bytes, slot.data.data());
    }
    send_stream_packet(packet.data(), bytes);
  }
}

void GvspRelay::serve_resend(const std::uint8_t* packet, std::size_t bytes) noexcept {
  if (bytes < kGvcpHeaderBytes + 12) {
    return;
  }
  resend_requests_.fetch_add(1);
  const auto block = static_cast<std::uint16_t>(get_be32(packet + 8));
  const std::uint32_t first = get_be32(packet + 12) & 0xffffffU;
  const std::uint32_t last = get_be32(packet + 16) & 0xffffffU;
  std::array<std::uint8_t, kMaxPacketBytes> out{};
  for (std::uint32_t id = first; id <= last && id - first < 65536; ++id) {
    std::size_t n = 0;
    {
      const std::lock_guard lock(mutex_);
      const auto hit = std::find_if(cache_.begin(), cache_.end(), [&](const CachedPacket& c) {
        return c.bytes != 0 && c.block == block && c.id == id;
      });
      if (hit != cache_.end()) {
        n = hit->bytes;
        std::copy_n(hit->data.data(), n, out.data());
      }
    }
    if (n == 0) {
      unavailable_.fetch_add(1);
      continue;
    }
    put_be16(out.data(), kGvspStatusResend);
    resent_.fetch_add(1);
    send_stream_packet(out.data(), n);
  }
}

}  // namespace lfr::hal::detail
