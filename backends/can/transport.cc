#include "backends/can/transport.h"

#include <arpa/inet.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fmt/format.h>

namespace crane::can {
namespace {

static_assert(sizeof(can_frame) == 16, "struct can_frame is 16 bytes");

can_frame ToWire(const Frame& f) {
  can_frame w{};
  w.can_id = (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
  w.can_dlc = f.len;
  std::memcpy(w.data, f.data.data(), 8);
  return w;
}

bool FromWire(const can_frame& w, Frame& f) {
  if (!(w.can_id & CAN_EFF_FLAG) || (w.can_id & (CAN_RTR_FLAG | CAN_ERR_FLAG))) {
    f.id = w.can_id & CAN_EFF_MASK;
    f.len = 0xFF;  // not a data frame of ours: the decoder rejects it
    return true;
  }
  f.id = w.can_id & CAN_EFF_MASK;
  f.len = w.can_dlc;
  std::memcpy(f.data.data(), w.data, 8);
  return true;
}

// Waits for the descriptor to be readable; false on timeout.
bool Wait(int fd, double timeout_s) {
  pollfd p{fd, POLLIN, 0};
  const int ms = timeout_s <= 0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1000.0));
  for (;;) {
    const int r = poll(&p, 1, ms);
    if (r >= 0) return r > 0;
    if (errno != EINTR) return false;
  }
}

class Socket : public Transport {
 public:
  ~Socket() override {
    if (fd_ >= 0) close(fd_);
  }
  const std::string& name() const override { return name_; }
  bool Receive(Frame& f, double timeout_s) override {
    if (!Wait(fd_, timeout_s)) return false;
    can_frame w{};
    const ssize_t n = recv(fd_, &w, sizeof w, MSG_DONTWAIT);
    if (n != static_cast<ssize_t>(sizeof w)) {
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return false;
      f.id = 0;
      f.len = 0xFF;  // a short datagram: malformed
      return true;
    }
    return FromWire(w, f);
  }

 protected:
  int fd_ = -1;
  std::string name_;
};

class Udp : public Socket {
 public:
  Udp(const std::string& spec, int local, int remote) {
    name_ = spec;
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd_ < 0) throw TransportError(fmt::format("{}: cannot open a UDP socket: {}", spec, std::strerror(errno)));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<uint16_t>(local));
    if (bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      throw TransportError(fmt::format("{}: cannot bind 127.0.0.1:{}: {}", spec, local, std::strerror(errno)));
    }
    peer_ = a;
    peer_.sin_port = htons(static_cast<uint16_t>(remote));
  }
  void Send(const Frame& f) override {
    const can_frame w = ToWire(f);
    if (sendto(fd_, &w, sizeof w, 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_) < 0 &&
        errno != ECONNREFUSED) {
      throw TransportError(fmt::format("{}: send failed: {}", name_, std::strerror(errno)));
    }
  }

 private:
  sockaddr_in peer_{};
};

class SocketCan : public Socket {
 public:
  explicit SocketCan(const std::string& iface) {
    name_ = iface;
    fd_ = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd_ < 0) {
      throw TransportError(fmt::format("{}: cannot open a SocketCAN socket: {}{}", iface, std::strerror(errno),
                                       errno == EAFNOSUPPORT ? " (this kernel has no CAN; use udp:LOCAL:REMOTE)" : ""));
    }
    ifreq ifr{};
    std::snprintf(ifr.ifr_name, IFNAMSIZ, "%s", iface.c_str());
    if (ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
      throw TransportError(fmt::format("{}: no such CAN interface: {}", iface, std::strerror(errno)));
    }
    // Bus errors and bus-off arrive as error frames: the decoder rejects them, the supervisor faults.
    const can_err_mask_t errors = CAN_ERR_MASK;
    setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors);
    sockaddr_can a{};
    a.can_family = AF_CAN;
    a.can_ifindex = ifr.ifr_ifindex;
    if (bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      throw TransportError(fmt::format("{}: cannot bind: {}", iface, std::strerror(errno)));
    }
  }
  void Send(const Frame& f) override {
    const can_frame w = ToWire(f);
    if (write(fd_, &w, sizeof w) != static_cast<ssize_t>(sizeof w)) {
      throw TransportError(fmt::format("{}: send failed: {}", name_, std::strerror(errno)));
    }
  }
};

}  // namespace

std::unique_ptr<Transport> OpenTransport(const std::string& spec) {
  if (spec.rfind("udp:", 0) == 0) {
    int local = 0, remote = 0;
    char extra = 0;
    if (std::sscanf(spec.c_str(), "udp:%d:%d%c", &local, &remote, &extra) != 2 || local < 1 || local > 65535 ||
        remote < 1 || remote > 65535) {
      throw TransportError(fmt::format("--can {}: expected udp:LOCAL_PORT:REMOTE_PORT", spec));
    }
    return std::make_unique<Udp>(spec, local, remote);
  }
  if (spec.empty() || spec.size() >= IFNAMSIZ) throw TransportError(fmt::format("--can '{}': not an interface name", spec));
  return std::make_unique<SocketCan>(spec);
}

}  // namespace crane::can
