// A shell command's exit code and output, for the tests that run the crane CLI end to end.
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace crane::tests {

struct Result {
  int code;
  std::string out;  // what the command printed (stderr too, if it redirects it)
};

inline Result RunShell(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, "popen failed: " + cmd};
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace crane::tests
