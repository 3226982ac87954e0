#include "backends/can/transport.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fmt/format.h>

namespace crane::can {
namespace {

static_assert(sizeof(can_frame) == 16, "struct can_frame is 16 bytes");

static_assert(CAN_ERR_TX_TIMEOUT == kErrTxTimeout && CAN_ERR_LOSTARB == kErrLostArbitration &&
                  CAN_ERR_CRTL == kErrController && CAN_ERR_PROT == kErrProtocol && CAN_ERR_TRX == kErrTransceiver &&
                  CAN_ERR_ACK == kErrAck && CAN_ERR_BUSOFF == kErrBusOff && CAN_ERR_BUSERROR == kErrBusError &&
                  CAN_ERR_RESTARTED == kErrRestarted && CAN_ERR_CNT == kErrCounters && CAN_ERR_FLAG == kErrFlag,
              "codec.h's error classes are linux/can/error.h's");

// A Frame as struct can_frame. A kMalformed frame goes out with its length
// field as it is (tests inject lengths above 8 that way); the data are always
// the 8 bytes of the struct.
can_frame ToWire(const Frame& f) {
  can_frame w{};
  switch (f.kind) {
    case Kind::kError:
      w.can_id = (f.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
      w.can_dlc = std::min<uint8_t>(f.len, CAN_MAX_DLEN);
      break;
    case Kind::kRemote:
      w.can_id = f.extended ? (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG : f.id & CAN_SFF_MASK;
      w.can_id |= CAN_RTR_FLAG;
      w.can_dlc = std::min<uint8_t>(f.len, CAN_MAX_DLEN);
      break;
    case Kind::kMalformed:
      w.can_id = (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
      w.can_dlc = f.dlc;
      break;
    case Kind::kData:
      w.can_id = f.extended ? (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG : f.id & CAN_SFF_MASK;
      w.can_dlc = std::min<uint8_t>(f.len, CAN_MAX_DLEN);
  }
  if (f.kind != Kind::kRemote) std::memcpy(w.data, f.data.data(), CAN_MAX_DLEN);
  return w;
}

// `n` bytes read into `w` (a buffer of at least sizeof w + 1): what they are.
// Never reads past the 8 data bytes, whatever the length field says.
Frame FromWire(const can_frame& w, ssize_t n) {
  Frame f;
  if (n != static_cast<ssize_t>(sizeof w)) {
    f.kind = Kind::kMalformed;
    f.received = static_cast<uint8_t>(std::min<ssize_t>(n, sizeof w + 1));
    uint8_t raw[sizeof w];
    std::memcpy(raw, &w, sizeof w);
    const int got = static_cast<int>(std::min<ssize_t>(n, sizeof w));
    uint32_t id = 0;
    std::memcpy(&id, raw, std::min(got, 4));  // what arrived of the identifier
    f.id = id & CAN_EFF_MASK;
    f.dlc = got > 4 ? raw[4] : 0;
    f.len = static_cast<uint8_t>(std::clamp(got - 8, 0, 8));
    std::memcpy(f.data.data(), raw + 8, f.len);
    return f;
  }
  f.extended = (w.can_id & CAN_EFF_FLAG) != 0;
  if (w.can_id & CAN_ERR_FLAG) {
    f.kind = Kind::kError;
    f.id = w.can_id & CAN_ERR_MASK;
    f.extended = true;
    f.len = std::min<uint8_t>(w.can_dlc, CAN_MAX_DLEN);
    std::memcpy(f.data.data(), w.data, f.len);
    return f;
  }
  f.id = w.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (w.can_dlc > CAN_MAX_DLEN) {
    f.kind = Kind::kMalformed;
    f.dlc = w.can_dlc;
    f.len = CAN_MAX_DLEN;  // the struct's 8 bytes, for the log
    std::memcpy(f.data.data(), w.data, CAN_MAX_DLEN);
    return f;
  }
  f.len = w.can_dlc;
  if (w.can_id & CAN_RTR_FLAG) {
    f.kind = Kind::kRemote;  // no data: len is the length requested
    return f;
  }
  std::memcpy(f.data.data(), w.data, f.len);
  return f;
}

double Now() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

// Waits up to `timeout_s` for `events` on the descriptor; its revents, 0 on
// timeout. A signal does not restart the whole wait, only what is left of it.
short Wait(int fd, short events, double timeout_s) {
  pollfd p{fd, events, 0};
  const double deadline = Now() + std::max(0.0, timeout_s);
  for (;;) {
    const double left = std::max(0.0, deadline - Now());
    timespec ts;
    ts.tv_sec = static_cast<time_t>(left);
    ts.tv_nsec = static_cast<long>((left - static_cast<double>(ts.tv_sec)) * 1e9);
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r > 0) return p.revents;
    if (r == 0) return 0;
    if (errno != EINTR) return POLLERR;  // the call that follows reports the error
    if (left <= 0) return 0;
  }
}

// What an errno means on a CAN interface, for the fault's message.
const char* Hint(int e) {
  switch (e) {
    case ENOBUFS: return " (the interface's transmit queue is full: no node acknowledging, or txqueuelen too short)";
    case ENETDOWN: return " (the interface is down)";
    case ENXIO:
    case ENODEV: return " (the interface has gone)";
    default: return "";
  }
}

void MakeNonBlocking(int fd, const std::string& name) {
  const int flags = fcntl(fd, F_GETFL);
  if (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) {
    throw InputError(fmt::format("{}: cannot make the socket non-blocking: {}", name, std::strerror(errno)));
  }
}

class Socket : public Transport {
 public:
  int fd() const override { return fd_; }
  ~Socket() override {
    if (fd_ >= 0) close(fd_);
  }
  const std::string& name() const override { return name_; }
  bool Receive(Frame& f, double timeout_s) override {
    // POLLERR too: a socket whose interface went down wakes with its error, which recv then reports.
    if (timeout_s > 0 && Wait(fd_, POLLIN, timeout_s) == 0) return false;
    // One byte more than a frame: a longer datagram is seen as one, not cut to size.
    union {
      can_frame w;
      uint8_t bytes[sizeof(can_frame) + 1];
    } buf{};
    const ssize_t n = recv(fd_, buf.bytes, sizeof buf.bytes, MSG_DONTWAIT);
    if (n < 0) {
      const int e = errno;
      if (e == EAGAIN || e == EWOULDBLOCK || e == EINTR || e == ECONNREFUSED) return false;
      throw TransportError(fmt::format("{}: receive failed: {}{}", name_, std::strerror(e), Hint(e)));
    }
    f = FromWire(buf.w, n);
    return true;
  }

 protected:
  // One frame out, never blocking: a full socket queue is waited for up to kSendTimeoutS.
  void SendBounded(const Frame& f, const sockaddr* to, socklen_t to_len) {
    const can_frame w = ToWire(f);
    const double deadline = Now() + kSendTimeoutS;
    for (;;) {
      const ssize_t n = sendto(fd_, &w, sizeof w, MSG_DONTWAIT | MSG_NOSIGNAL, to, to_len);
      if (n == static_cast<ssize_t>(sizeof w)) return;
      if (n >= 0) throw TransportError(fmt::format("{}: send failed: {} of {} bytes written", name_, n, sizeof w));
      const int e = errno;
      if (e == EINTR) continue;
      if (e == ECONNREFUSED && to) return;  // UDP: nobody listening on the peer port (yet)
      if (e != EAGAIN && e != EWOULDBLOCK) {
        throw TransportError(fmt::format("{}: send failed: {}{}", name_, std::strerror(e), Hint(e)));
      }
      const double left = deadline - Now();
      if (left <= 0) {
        throw TransportError(fmt::format("{}: send failed: the socket's queue stayed full for {:.0f} ms (EAGAIN: "
                                         "frames are not leaving; is any node acknowledging?)",
                                         name_, kSendTimeoutS * 1e3));
      }
      Wait(fd_, POLLOUT, left);
    }
  }

  int fd_ = -1;
  std::string name_;
};

class Udp : public Socket {
 public:
  Udp(const std::string& spec, int local, int remote) {
    name_ = spec;
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    if (fd_ < 0) throw InputError(fmt::format("{}: cannot open a UDP socket: {}", spec, std::strerror(errno)));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<uint16_t>(local));
    if (bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      throw InputError(fmt::format("{}: cannot bind 127.0.0.1:{}: {}", spec, local, std::strerror(errno)));
    }
    peer_ = a;
    peer_.sin_port = htons(static_cast<uint16_t>(remote));
  }
  void Send(const Frame& f) override { SendBounded(f, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_); }

 private:
  sockaddr_in peer_{};
};

// A SocketCAN raw socket, or any descriptor carrying struct can_frame per
// message (the tests' socketpair): the same reading, writing and error-frame
// code after the socket is opened.
class SocketCan : public Socket {
 public:
  SocketCan(int fd, const std::string& name) {
    fd_ = fd;
    name_ = name;
    MakeNonBlocking(fd, name);  // after fd_ is set: the destructor closes it if this throws
  }
  void Send(const Frame& f) override { SendBounded(f, nullptr, 0); }
};

std::unique_ptr<Transport> OpenSocketCan(const std::string& iface) {
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
  if (fd < 0) {
    throw InputError(fmt::format("{}: cannot open a SocketCAN socket: {}{}", iface, std::strerror(errno),
                                 errno == EAFNOSUPPORT ? " (this kernel has no CAN; use udp:LOCAL:REMOTE)" : ""));
  }
  auto t = AdoptSocketCanFd(fd, iface);  // closes fd on every exit from here
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, IFNAMSIZ, "%s", iface.c_str());
  if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    throw InputError(fmt::format("{}: no such CAN interface: {}", iface, std::strerror(errno)));
  }
  // Bus errors, bus-off, controller and protocol problems arrive as error
  // frames, and CanCrane faults on them; lost arbitration is not requested:
  // it is how a shared bus works (the controller retries), not an error.
  const can_err_mask_t errors = CAN_ERR_MASK & ~CAN_ERR_LOSTARB;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) != 0) {
    throw InputError(fmt::format("{}: cannot enable error frames: {}", iface, std::strerror(errno)));
  }
  sockaddr_can a{};
  a.can_family = AF_CAN;
  a.can_ifindex = ifr.ifr_ifindex;
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    throw InputError(fmt::format("{}: cannot bind: {}", iface, std::strerror(errno)));
  }
  return t;
}

}  // namespace

std::unique_ptr<Transport> OpenTransport(const std::string& spec) {
  if (spec.rfind("udp:", 0) == 0) {
    // Two ports of 1-5 digits each, nothing else (no sign, spaces or overflow as sscanf("%d") allows).
    auto port = [](const std::string& p) {
      if (p.empty() || p.size() > 5) return 0;
      int v = 0;
      for (const char c : p) {
        if (c < '0' || c > '9') return 0;
        v = 10 * v + (c - '0');
      }
      return v <= 65535 ? v : 0;
    };
    const size_t colon = spec.find(':', 4);
    const int local = colon == std::string::npos ? 0 : port(spec.substr(4, colon - 4));
    const int remote = colon == std::string::npos ? 0 : port(spec.substr(colon + 1));
    if (local < 1 || remote < 1) {
      throw InputError(fmt::format("--can {}: expected udp:LOCAL_PORT:REMOTE_PORT", spec));
    }
    return std::make_unique<Udp>(spec, local, remote);
  }
  if (spec.empty() || spec.size() >= IFNAMSIZ) throw InputError(fmt::format("--can '{}': not an interface name", spec));
  return OpenSocketCan(spec);
}

std::unique_ptr<Transport> AdoptSocketCanFd(int fd, const std::string& name) {
  return std::make_unique<SocketCan>(fd, name);
}

}  // namespace crane::can
