// Where the shipped files are (core/install_paths.h): beside the program, or where a library loaded into another
// program (the Python package) says.
#include "core/install_paths.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace crane::core {
namespace {

TEST(InstallPaths, BesideTheProgramUnlessALibrarySaysWhere) {
  const auto exe = std::filesystem::canonical("/proc/self/exe");
  const auto beside = exe.parent_path().parent_path() / "share" / "crane";
  EXPECT_EQ(ShareDir(), std::filesystem::weakly_canonical(beside).string());
  const auto dir = std::filesystem::temp_directory_path() / "crane-share-dir-test";
  std::filesystem::create_directories(dir / "mjcf");
  SetShareDir((dir / "." / "mjcf" / "..").string());  // resolved
  EXPECT_EQ(ShareDir(), std::filesystem::canonical(dir).string());
  EXPECT_EQ(SharePath("mjcf"), std::filesystem::canonical(dir / "mjcf").string());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace crane::core
