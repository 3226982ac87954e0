// Logging out of the 100 Hz loop: the loop pushes plain records into a
// preallocated single-producer, single-consumer ring (moodycamel's
// BlockingReaderWriterCircularBuffer: try_enqueue never allocates or
// blocks); a writer thread formats them and writes the file.
// - What survives a crash: the writer formats whole lines into its own buffer
//   and hands them to the file in one unbuffered write, at least every
//   kFlushPeriod_s (and whenever the ring runs empty), so the file always ends
//   on a complete line and holds everything up to at most 100 ms before a
//   SIGKILL; no stdio buffer of unbounded age cuts a line.
// - A full ring drops the record, counts it, and the next record written is
//   preceded by a marker line ("# N records dropped here ...") saying where.
// - Close drains every record and joins the writer; `cut` (a signal during
//   the flush) ends the drain early with a marker saying how many were lost.
#pragma once

#include <fmt/format.h>
#include <readerwriterqueue/readerwritercircularbuffer.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <iterator>
#include <string_view>
#include <thread>

#include "core/atomic_file.h"

namespace crane::runtime {

template <class Record>
class AsyncLog {
 public:
  static constexpr double kFlushPeriod_s = 0.1;  // the most a crash can lose [s of wall time]
  // Appends one record's text (whole lines, each ending in '\n') to the buffer.
  using Format = std::function<void(fmt::memory_buffer&, const Record&)>;
  // `file` may be null or have no file open (nothing is logged); `capacity`
  // records are allocated here, once. `hold` (tests: a disk that stalls for the whole run): the
  // writer takes nothing from the ring until Close.
  AsyncLog(io::AtomicFile* file, size_t capacity, Format format, bool hold = false)
      : file_(file && file->get() ? file : nullptr),
        format_(std::move(format)),
        ring_(file_ ? capacity : 1),
        hold_(hold) {
    // The file should be unbuffered (io::KeptLog): each Write is then one write(2) of whole lines.
    if (file_) writer_ = std::thread([this] { Drain(); });
  }
  ~AsyncLog() { Close(); }
  AsyncLog(const AsyncLog&) = delete;
  AsyncLog& operator=(const AsyncLog&) = delete;

  // Drains every record pushed so far and ends the writer; Push after it drops. If `cut`
  // becomes true meanwhile (checked between records), the rest are counted, not written.
  void Close(std::function<bool()> cut = nullptr) {
    if (!file_ || !writer_.joinable()) return;
    cut_ = std::move(cut);
    done_ = true;  // the writer sees it within its 20 ms wait, drains the rest and ends
    writer_.join();
  }

  // From the loop: never blocks, never allocates.
  void Push(const Record& r) {
    if (!file_ || done_.load(std::memory_order_relaxed)) return;
    if (ring_.try_enqueue(Slot{r, pending_drops_})) {
      pending_drops_ = 0;
    } else {
      ++pending_drops_;
      dropped_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  long dropped() const { return dropped_.load(); }
  long not_written() const { return not_written_.load(); }  // left in the ring by a cut flush
  bool enabled() const { return file_ != nullptr; }

 private:
  struct Slot {
    Record record;
    long dropped_before = 0;  // records the full ring refused just before this one
  };
  void Marker(long n) {
    fmt::format_to(std::back_inserter(buffer_),
                   "# {} records dropped here: the log's ring was full (the disk did not keep up)\n", n);
  }
  void Flush() {
    if (buffer_.size() == 0) return;
    file_->Write(std::string_view(buffer_.data(), buffer_.size()));
    buffer_.clear();
    last_flush_ = std::chrono::steady_clock::now();
  }
  void Add(const Slot& s) {
    if (s.dropped_before > 0) Marker(s.dropped_before);
    format_(buffer_, s.record);
    const double age = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_flush_).count();
    if (age >= kFlushPeriod_s || buffer_.size() >= (1u << 16)) Flush();
  }
  void Drain() {
    Slot s;
    last_flush_ = std::chrono::steady_clock::now();
    while (!done_.load()) {
      if (hold_) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      if (ring_.wait_dequeue_timed(s, 20000)) {  // [us]
        Add(s);
      } else {
        Flush();  // the ring is empty: what is formatted goes out now
      }
    }
    // What the loop pushed before it ended, unless a signal cuts the flush short.
    long left = 0;
    while (ring_.try_dequeue(s)) {
      if (left == 0 && !(cut_ && cut_())) {
        Add(s);
      } else {
        left += 1 + s.dropped_before;
      }
    }
    if (left > 0) {
      fmt::format_to(std::back_inserter(buffer_), "# {} records not written: the flush was cut by a signal\n", left);
      not_written_ = left;
    } else if (pending_drops_ > 0) {
      Marker(pending_drops_);  // the last records were the dropped ones
    }
    Flush();
  }

  io::AtomicFile* file_;
  Format format_;
  moodycamel::BlockingReaderWriterCircularBuffer<Slot> ring_;
  bool hold_ = false;
  std::thread writer_;
  std::atomic<bool> done_{false};
  std::atomic<long> dropped_{0}, not_written_{0};
  long pending_drops_ = 0;  // the loop's (the writer reads it only after done_)
  std::function<bool()> cut_;
  fmt::memory_buffer buffer_;  // the writer's
  std::chrono::steady_clock::time_point last_flush_;
};

}  // namespace crane::runtime
