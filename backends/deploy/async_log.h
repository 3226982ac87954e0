// Logging out of the 100 Hz loop: the loop pushes plain records into a
// preallocated single-producer, single-consumer ring (moodycamel's
// BlockingReaderWriterCircularBuffer: try_enqueue never allocates or
// blocks); a writer thread formats them and writes the file. A full ring
// drops the record and counts it (the summary says how many) rather than
// stall the loop on a slow disk. The destructor drains every record and
// joins the writer.
#pragma once

#include <readerwriterqueue/readerwritercircularbuffer.h>

#include <atomic>
#include <functional>
#include <thread>

#include "core/atomic_file.h"

namespace crane::deploy {

template <class Record>
class AsyncLog {
 public:
  // Writes through AtomicFile's Print/Write, which never throw: a failed
  // write is kept in the file (WriteError) for the caller to report.
  using Format = std::function<void(io::AtomicFile&, const Record&)>;
  // `file` may be null or have no file open (nothing is logged); `capacity`
  // records are allocated here, once.
  AsyncLog(io::AtomicFile* file, size_t capacity, Format format)
      : file_(file && file->get() ? file : nullptr), format_(std::move(format)), ring_(file_ ? capacity : 1) {
    if (file_) writer_ = std::thread([this] { Drain(); });
  }
  ~AsyncLog() { Close(); }
  // Drains every record pushed so far and ends the writer; Push after it drops.
  void Close() {
    if (!file_ || !writer_.joinable()) return;
    done_ = true;  // the writer sees it within its 20 ms wait, drains the rest and ends
    writer_.join();
  }
  AsyncLog(const AsyncLog&) = delete;
  AsyncLog& operator=(const AsyncLog&) = delete;

  // From the loop: never blocks, never allocates.
  void Push(const Record& r) {
    if (!file_ || done_.load(std::memory_order_relaxed)) return;
    if (!ring_.try_enqueue(r)) dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  long dropped() const { return dropped_.load(); }
  bool enabled() const { return file_ != nullptr; }

 private:
  void Drain() {
    Record r;
    while (!done_.load()) {
      if (ring_.wait_dequeue_timed(r, 20000)) format_(*file_, r);  // [us]
    }
    while (ring_.try_dequeue(r)) format_(*file_, r);  // what the loop pushed before it ended
  }

  io::AtomicFile* file_;
  Format format_;
  moodycamel::BlockingReaderWriterCircularBuffer<Record> ring_;
  std::thread writer_;
  std::atomic<bool> done_{false};
  std::atomic<long> dropped_{0};
};

}  // namespace crane::deploy
