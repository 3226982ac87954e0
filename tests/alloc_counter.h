// Counts heap allocations, to check that a cyclic step makes none. Include
// in exactly one file of a test binary (it replaces operator new). Every
// thread counts unless g_count_all_threads is false; then only threads that
// set t_count_allocations.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

inline std::atomic<long> g_allocations{0};
inline std::atomic<bool> g_count_all_threads{true};
inline thread_local bool t_count_allocations = false;

void* operator new(std::size_t n) {
  if (g_count_all_threads.load(std::memory_order_relaxed) || t_count_allocations) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
