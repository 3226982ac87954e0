// --shard I/N and Slurm's array variables, read strictly (core/number.h).
#include <fmt/format.h>

#include <cstdlib>

#include "core/number.h"
#include "studies/batch.h"

namespace crane::studies {

Shard ParseShard(const std::string& text) {
  if (!text.empty()) {
    const auto slash = text.find('/');
    const auto i = slash == std::string::npos ? std::nullopt : ParseInteger(std::string_view(text).substr(0, slash));
    const auto n = slash == std::string::npos ? std::nullopt : ParseInteger(std::string_view(text).substr(slash + 1));
    if (!i || !n || *n < 1 || *i < 1 || *i > *n || *n > 1000000) {
      throw InputError(fmt::format("--shard {}: expected I/N with 1 <= I <= N", text));
    }
    return {static_cast<int>(*i), static_cast<int>(*n)};
  }
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  if (!id) return {};
  // Each variable whole digits (core/number.h), or the batch refuses to start: a garbled one must
  // not run shard 1 of 1 (every case) on every task of the array.
  auto variable = [](const char* name, long long fallback) {
    const char* v = std::getenv(name);
    if (!v) return fallback;
    const auto x = ParseInteger(v);
    if (!x || *x < 0 || *x > 1000000) {
      throw InputError(fmt::format("{}='{}': expected a whole number in [0, 1000000]", name, v));
    }
    return *x;
  };
  const long long task = variable("SLURM_ARRAY_TASK_ID", 0), lo = variable("SLURM_ARRAY_TASK_MIN", 0),
                  n = variable("SLURM_ARRAY_TASK_COUNT", 1);
  if (n < 1 || task - lo < 0 || task - lo >= n) {
    throw InputError(
        fmt::format("SLURM_ARRAY_TASK_ID {} does not fit SLURM_ARRAY_TASK_COUNT {} (min {})", task, n, lo));
  }
  return {static_cast<int>(task - lo + 1), static_cast<int>(n)};
}

}  // namespace crane::studies
