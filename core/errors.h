// The project's one mapping from what went wrong to an exit code
// (apps/cli_base.cc RunCli translates in one place):
//   InputError  bad usage or input, exit code 2, the message naming the file,
//               line, key or value at fault;
//   IoError     a file or folder the system would not write (disk full,
//               permission, no such folder), exit code 1, the message naming
//               the path and the system's reason;
//   any other   a run that cannot go on, exit code 1. A run that fails a
//               check or faults is exit code 1 too, as a result, not an
//               exception.
#pragma once

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace crane {

// Bad usage or bad input: exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An input/output failure: exit code 1.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "PATH: cannot WHAT: REASON", the reason from errno (or `err`).
inline std::string IoMessage(const std::string& path, const char* what, int err = errno) {
  return path + ": cannot " + what + ": " + std::strerror(err);
}

}  // namespace crane
