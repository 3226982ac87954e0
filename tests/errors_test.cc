// core/errors.h: the one mapping from an exception to an exit code and the
// line printed, for every program of the project.
#include <gtest/gtest.h>

#include <stdexcept>

#include "core/errors.h"

namespace crane {
namespace {

TEST(Errors, AnInputErrorIsExitTwoAndNamesItsPlace) {
  const InputError e = InputError::At("a.yaml", 7, "controller.kp", "-1 is outside [0, 1000] 1/m");
  EXPECT_EQ(std::string(e.what()), "a.yaml:7: controller.kp: -1 is outside [0, 1000] 1/m");
  EXPECT_EQ(e.key(), "controller.kp");
  EXPECT_EQ(ExitCodeOf(e), kExitInput);
  EXPECT_EQ(kExitInput, 2);
  EXPECT_EQ(ExitMessage("crane", e), "crane: a.yaml:7: controller.kp: -1 is outside [0, 1000] 1/m");
  EXPECT_EQ(InputError("--shard 3/2: expected I/N").key(), "");
}

TEST(Errors, AnIoErrorIsExitOneWithPathAndReason) {
  const IoError e(IoMessage("/proc/x/out.csv", "write", ENOENT));
  EXPECT_EQ(std::string(e.what()), "/proc/x/out.csv: cannot write: No such file or directory");
  EXPECT_EQ(ExitCodeOf(e), kExitFailed);
  EXPECT_EQ(kExitFailed, 1);
  EXPECT_EQ(ExitMessage("crane", e), "crane: /proc/x/out.csv: cannot write: No such file or directory");
}

TEST(Errors, AnyOtherIsAFailedRunExitOne) {
  const std::runtime_error e("the plant did not settle");
  EXPECT_EQ(ExitCodeOf(e), kExitFailed);
  EXPECT_EQ(ExitMessage("crane-deploy", e), "crane-deploy: error: the plant did not settle");
  // Caught as its base, an input error is still one (the mapping looks at what was thrown).
  try {
    throw InputError("bad");
  } catch (const std::exception& x) {
    EXPECT_EQ(ExitCodeOf(x), kExitInput);
  }
}

}  // namespace
}  // namespace crane
