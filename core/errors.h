// The project's error classes and its one mapping from what went wrong to an
// exit code (ExitCodeOf; apps/cli_base.cc RunCli prints and returns it):
//   InputError  bad usage or input, exit code 2, the message naming the file,
//               line, key or value at fault (and key() the key, for a caller
//               that points the error at where the value came from);
//   IoError     a file or folder the system would not write (disk full,
//               permission, no such folder), exit code 1, the message naming
//               the path and the system's reason;
//   any other   a run that cannot go on, exit code 1. A run that fails a
//               check or faults is exit code 1 too, as a result, not an
//               exception.
// A layer adds a class only where a caller tells it from these (a plot that
// fails is reported, not fatal: renders::RenderError; a bus that fails mid-run
// is a fault of the crane interface: can::TransportError). Nothing re-wraps one
// error as another: each is thrown as what it is, where it is known.
#pragma once

#include <cerrno>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

namespace crane {

// Bad usage or bad input: exit code 2.
class InputError : public std::runtime_error {
 public:
  // `what` names the file, line and key itself; `key` is the key path at fault ("" when the
  // file or option as a whole is).
  explicit InputError(const std::string& what, std::string key = "") : std::runtime_error(what), key_(std::move(key)) {}
  // "FILE:LINE: KEY: WHAT", the form of every error about a value in a file.
  static InputError At(const std::string& file, int line, const std::string& key, const std::string& what) {
    return InputError(file + ":" + std::to_string(line) + ": " + key + ": " + what, key);
  }
  const std::string& key() const { return key_; }

 private:
  std::string key_;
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

// The exit codes of every program of the project.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;  // a run failed, a check did not pass, or a file could not be written
inline constexpr int kExitInput = 2;   // bad usage or bad input

// The one mapping: an InputError is bad input (2), anything else a failed run (1).
inline int ExitCodeOf(const std::exception& e) {
  return dynamic_cast<const InputError*>(&e) != nullptr ? kExitInput : kExitFailed;
}

// The line a program prints for `e`: "PROGRAM: MESSAGE" when the message says what is at fault
// (input, a path), "PROGRAM: error: MESSAGE" for any other failure.
inline std::string ExitMessage(const std::string& program, const std::exception& e) {
  const bool named = dynamic_cast<const InputError*>(&e) != nullptr || dynamic_cast<const IoError*>(&e) != nullptr;
  return program + (named ? ": " : ": error: ") + e.what();
}

}  // namespace crane
