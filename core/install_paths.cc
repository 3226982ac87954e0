#include "core/install_paths.h"

#include <filesystem>
#include <system_error>
#include <utility>

namespace crane::core {
namespace {

namespace fs = std::filesystem;

// The path itself, resolved (links, "..") where it exists, otherwise only normalized.
std::string Resolved(const fs::path& p) {
  std::error_code ec;
  const fs::path real = fs::canonical(p, ec);
  return (ec ? p.lexically_normal() : real).string();
}

std::string& Override() {
  static std::string dir;  // "" : beside the program
  return dir;
}

}  // namespace

void SetShareDir(std::string dir) { Override() = Resolved(fs::path(std::move(dir))); }

std::string ShareDir() {
  if (!Override().empty()) return Override();
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  // Without /proc (never on Linux), relative to the working directory: a path that names itself in any error.
  const fs::path bin = ec ? fs::path("bin") : exe.parent_path();
  return Resolved(bin.parent_path() / "share" / "crane");
}

std::string SharePath(std::string_view relative) { return Resolved(fs::path(ShareDir()) / relative); }

}  // namespace crane::core
