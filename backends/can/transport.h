// What carries CAN frames: a SocketCAN raw socket on a named interface, or
// UDP on loopback carrying Linux's struct can_frame layout (16 bytes: id with
// the extended-frame flag, length, three pad bytes, eight data bytes). The
// second lets two processes exchange the same frames through the same code
// above the socket on a kernel without CAN (this machine's).
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "backends/can/codec.h"

namespace crane::can {

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Transport {
 public:
  virtual ~Transport() = default;
  virtual void Send(const Frame& f) = 0;                      // throws TransportError
  virtual bool Receive(Frame& f, double timeout_s) = 0;       // false: nothing within the timeout
  virtual const std::string& name() const = 0;
};

// "udp:LOCAL_PORT:REMOTE_PORT" (127.0.0.1), or a CAN interface name ("can0",
// "vcan0") for SocketCAN. Throws TransportError naming the spec and the reason.
std::unique_ptr<Transport> OpenTransport(const std::string& spec);

}  // namespace crane::can
