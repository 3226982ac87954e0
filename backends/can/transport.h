// What carries CAN frames: a SocketCAN raw socket on a named interface, or
// UDP on loopback carrying Linux's struct can_frame layout (16 bytes: id with
// the extended-frame flag, length, three pad bytes, eight data bytes). The
// second lets two processes exchange the same frames through the same code
// above the socket on a kernel without CAN (this machine's).
//
// Nothing here can hang: descriptors are non-blocking and every wait is a
// poll with a bound. A send that finds the socket's queue full waits for room
// at most kSendTimeoutS, then throws (EAGAIN); ENOBUFS (the interface's
// transmit queue full: no node acknowledging, a txqueuelen too short),
// ENETDOWN and every other error throw at once. A CanCrane that catches the
// throw faults in that very cycle.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "backends/can/codec.h"
#include "core/errors.h"

namespace crane::can {

// A bus that fails while it runs (send, receive): CanCrane makes it the crane
// interface's fault. A bus that cannot be opened is bad input (InputError, exit 2).
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How long a send waits for room in a full socket queue [s of wall time]: a
// fifth of a 10 ms cycle. A frame takes 0.25 ms on a 500 kbit/s bus; a queue
// that has not moved for 8 frame times is not draining.
inline constexpr double kSendTimeoutS = 0.002;

class Transport {
 public:
  virtual ~Transport() = default;
  // Throws TransportError naming the interface and the errno (above).
  virtual void Send(const Frame& f) = 0;
  // false: nothing within the timeout (a signal does not extend it). Whatever arrives is a Frame: data,
  // remote, error frame, or kMalformed (a short or long read, a length field
  // above 8); `len` is never above 8. Throws TransportError if the socket fails.
  virtual bool Receive(Frame& f, double timeout_s) = 0;
  virtual const std::string& name() const = 0;
  // The descriptor to poll for readability (-1: none; Receive's timeout is the only wait).
  virtual int fd() const { return -1; }
};

// "udp:LOCAL_PORT:REMOTE_PORT" (127.0.0.1), or a CAN interface name ("can0",
// "vcan0") for SocketCAN. Throws InputError naming the spec and the reason.
std::unique_ptr<Transport> OpenTransport(const std::string& spec);

// The SocketCAN transport on a descriptor already opened (and bound): a CAN
// raw socket (OpenTransport's, after socket/bind) or anything else carrying
// one struct can_frame per message, e.g. a socketpair(AF_UNIX, SOCK_SEQPACKET)
// in the tests. Takes ownership of `fd` and makes it non-blocking.
std::unique_ptr<Transport> AdoptSocketCanFd(int fd, const std::string& name);

}  // namespace crane::can
