// The crane CLI run end to end for the tests: its output and exit code (stderr with stdout), and
// what a failed run must show. Needs CRANE_BIN (the program's path, tests/CMakeLists.txt).
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "tests/run_shell.h"

namespace crane::tests {

inline Result RunCrane(const std::string& args) { return RunShell(std::string(CRANE_BIN) + " " + args + " 2>&1"); }

// Bad input: exit code 2 and a message naming each of `needles`.
inline ::testing::AssertionResult IsUsageError(const Result& r, std::initializer_list<std::string> needles = {}) {
  if (r.code != 2) return ::testing::AssertionFailure() << "exit code " << r.code << ", not 2:\n" << r.out;
  for (const auto& n : needles)
    if (r.out.find(n) == std::string::npos)
      return ::testing::AssertionFailure() << "no '" << n << "' in:\n" << r.out;
  return ::testing::AssertionSuccess();
}
inline ::testing::AssertionResult IsUsageError(const Result& r, const std::string& needle) {
  return IsUsageError(r, {needle});
}

// An I/O failure: exit code 1, a message naming the path and the system's reason.
inline ::testing::AssertionResult IsIoError(const Result& r, const std::string& path, const std::string& reason) {
  if (r.code != 1) return ::testing::AssertionFailure() << "exit code " << r.code << ", not 1:\n" << r.out;
  for (const auto& n : {path, reason})
    if (r.out.find(n) == std::string::npos) return ::testing::AssertionFailure() << "no '" << n << "' in:\n" << r.out;
  return ::testing::AssertionSuccess();
}

}  // namespace crane::tests
