#include "core/pacer.h"

#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fmt/format.h>

namespace crane::core {
namespace {
double Seconds(const timespec& t) { return t.tv_sec + t.tv_nsec * 1e-9; }
}  // namespace

Pacer::Pacer(double period, double time_scale, long cycles)
    : wall_period_(period / time_scale), time_scale_(time_scale), wakes_(static_cast<size_t>(std::max(0L, cycles))) {
  clock_gettime(CLOCK_MONOTONIC, &start_);
}

double Pacer::WaitFor(long k, const std::atomic<int>* stop) {
  const double target = Seconds(start_) + k * wall_period_;
  timespec now;
  for (;;) {
    clock_gettime(CLOCK_MONOTONIC, &now);
    if (Seconds(now) >= target) break;
    if (stop && stop->load()) return -1.0;
    const double until = stop ? std::min(target, Seconds(now) + kStopPoll_s) : target;
    timespec t;
    t.tv_sec = static_cast<time_t>(std::floor(until));
    t.tv_nsec = std::min(999999999L, static_cast<long>((until - std::floor(until)) * 1e9));
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr);  // EINTR: look again
  }
  const double late = LateFromUs(LateUs(Seconds(now) - target, time_scale_), time_scale_);
  if (Overrun(late, wall_period_)) ++overruns_;
  if (n_ < wakes_.size()) wakes_[n_++] = Seconds(now);
  return late;
}

std::string Pacer::Stall(long k, double late, int max_cycles) const {
  return Stall(k, late, max_cycles, wall_period_, overruns_);
}

std::string Pacer::Stall(long k, double late, int max_cycles, double wall_period, long overruns) {
  if (!(late > max_cycles * wall_period)) return "";
  return fmt::format("the control loop stalled: cycle {} began {:.0f} ms late (more than {} cycles of {:.0f} ms; "
                     "{} overruns so far)",
                     k, late * 1e3, max_cycles, wall_period * 1e3, overruns);
}

int64_t Pacer::LateUs(double late, double time_scale) { return std::llround(late * time_scale * 1e6); }
double Pacer::LateFromUs(int64_t late_us, double time_scale) {
  return static_cast<double>(late_us) * 1e-6 / time_scale;
}

Pacer::Stats Pacer::Statistics() const {
  Stats s;
  s.overruns = overruns_;
  if (n_ < 3) return s;
  std::vector<double> d, j;
  for (size_t i = 1; i < n_; ++i) {
    d.push_back(wakes_[i] - wakes_[i - 1]);
    j.push_back(std::abs(d.back() - wall_period_));
  }
  std::sort(d.begin(), d.end());
  std::sort(j.begin(), j.end());
  s.p50 = d[d.size() / 2];
  s.p99 = d[std::min(d.size() - 1, d.size() * 99 / 100)];
  s.max = d.back();
  s.jitter_p99 = j[std::min(j.size() - 1, j.size() * 99 / 100)];
  return s;
}

std::string TryRealtimePriority() {
  sched_param p{};
  p.sched_priority = 50;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
    return fmt::format("no real-time priority (SCHED_FIFO 50: {}); running with normal scheduling",
                       std::strerror(errno));
  }
  return "";
}

std::string TryLockMemory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    return fmt::format("mlockall: {}; pages may fault in the loop", std::strerror(errno));
  return "";
}

std::string TryPinToCpu(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof set, &set) != 0) return fmt::format("CPU affinity {}: {}", cpu, std::strerror(errno));
  return "";
}

}  // namespace crane::core
