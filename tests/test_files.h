// Files for tests: a fresh folder under the test's temporary directory, a
// file written into it, a file read back whole.
#pragma once

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace crane::test {

// A fresh folder for the running test: `name` and the test's own name, so that two tests of one
// fixture, which ctest runs as two processes side by side, never remove each other's files.
inline std::string Dir(const std::string& name) {
  std::string folder = name;
  if (const auto* t = ::testing::UnitTest::GetInstance()->current_test_info()) {
    folder += std::string("-") + t->test_suite_name() + "." + t->name();
  }
  for (char& c : folder) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.' && c != '_') c = '_';
  }
  const auto d = std::filesystem::path(::testing::TempDir()) / folder;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

inline std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string p = dir + "/" + name;
  std::ofstream(p) << text;
  return p;
}

inline std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace crane::test
