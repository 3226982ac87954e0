// Pacing a 100 Hz loop against the wall clock (absolute-time sleeps on
// CLOCK_MONOTONIC, so errors do not accumulate), with a time scale for
// tests, and the loop's timing statistics.
#pragma once

#include <atomic>
#include <cstdint>
#include <ctime>
#include <string>
#include <vector>

namespace crane::core {

class Pacer {
 public:
  // period [s] of controller time; time_scale > 1 runs faster than real time;
  // statistics over the first `cycles` cycles (preallocated: WaitFor does not allocate).
  Pacer(double period, double time_scale, long cycles);
  // Sleeps until cycle k's start; returns how late it woke [s of wall time], in whole microseconds
  // of controller time (LateUs: what the deploy log stamps the cycle's frames with). With `stop`, it
  // sleeps in slices of at most kStopPoll_s and returns early (-1) once *stop is nonzero, so a
  // signal handled on another thread still ends a long period (time scale 0.01: 1 s) at once.
  static constexpr double kStopPoll_s = 0.01;
  double WaitFor(long k, const std::atomic<int>* stop = nullptr);
  // A stall of the loop itself: cycle k began `late` (WaitFor's) more than `max_cycles` periods
  // late. Beyond the sensor timeout's bound the loop could not have read the frames in time; said
  // as what it is, not as missing frames. "" or why; formats only when it is a stall.
  std::string Stall(long k, double late, int max_cycles) const;
  // The same bound and message on given figures: the one definition, which crane replay applies to
  // a real-time deploy log's stamps. `overruns`: cycles so far (k's included) late by more than a period.
  static std::string Stall(long k, double late, int max_cycles, double wall_period, long overruns);
  static bool Overrun(double late, double wall_period) { return late > wall_period; }
  // Lateness [s of wall time] in whole microseconds of controller time, and back: a log stamped with
  // LateUs gives its replay exactly the number the pacer judged.
  static int64_t LateUs(double late, double time_scale);
  static double LateFromUs(int64_t late_us, double time_scale);
  // Cycle time statistics over the cycles so far [s of wall time].
  struct Stats {
    double p50 = 0, p99 = 0, max = 0;  // cycle-to-cycle period
    double jitter_p99 = 0;             // |period - nominal|, 99th percentile
    long overruns = 0;                 // cycles that woke more than one period late
  };
  Stats Statistics() const;

 private:
  timespec start_{};
  double wall_period_, time_scale_;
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

}  // namespace crane::core
