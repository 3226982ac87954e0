// The project's one mapping from what went wrong to an exit code
// (apps/main.cc translates in one place): bad input is exit code 2, with a
// message naming the file, line, key or value at fault; a run that fails a
// check or faults is exit code 1 (a result, not an exception).
#pragma once

#include <stdexcept>

namespace crane {

// Bad usage or bad input: exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace crane
