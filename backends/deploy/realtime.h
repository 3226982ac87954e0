// Pacing a 100 Hz loop against the wall clock (absolute-time sleeps on
// CLOCK_MONOTONIC, so errors do not accumulate), with a time scale for
// tests, and the loop's timing statistics.
#pragma once

#include <atomic>
#include <ctime>
#include <string>
#include <vector>

namespace crane::deploy {

class Pacer {
 public:
  // period [s] of controller time; time_scale > 1 runs faster than real time;
  // statistics over the first `cycles` cycles (preallocated: WaitFor does not allocate).
  Pacer(double period, double time_scale, long cycles);
  // Sleeps until cycle k's start; returns how late it woke [s of wall time]. With `stop`, it
  // sleeps in slices of at most kStopPoll_s and returns early (-1) once *stop is nonzero, so a
  // signal handled on another thread still ends a long period (time scale 0.01: 1 s) at once.
  static constexpr double kStopPoll_s = 0.01;
  double WaitFor(long k, const std::atomic<int>* stop = nullptr);
  // A stall of the loop itself: cycle k began `late` (WaitFor's) more than `max_cycles` periods
  // late. Beyond the sensor timeout's bound the loop could not have read the frames in time; said
  // as what it is, not as missing frames. "" or why; formats only when it is a stall.
  std::string Stall(long k, double late, int max_cycles) const;
  // Cycle time statistics over the cycles so far [s of wall time].
  struct Stats {
    double p50 = 0, p99 = 0, max = 0;  // cycle-to-cycle period
    double jitter_p99 = 0;             // |period - nominal|, 99th percentile
    long overruns = 0;                 // cycles that woke more than one period late
  };
  Stats Statistics() const;

 private:
  timespec start_{};
  double wall_period_;
  std::vector<double> wakes_;
  size_t n_ = 0;
  long overruns_ = 0;
};

// Asks for SCHED_FIFO; returns "" or a warning saying why not.
std::string TryRealtimePriority();
// Locks every page of the process in memory (mlockall), so the loop never
// waits for a page fault; returns "" or a warning saying why not.
std::string TryLockMemory();
// Pins the calling thread to one CPU; returns "" or a warning.
std::string TryPinToCpu(int cpu);

}  // namespace crane::deploy
