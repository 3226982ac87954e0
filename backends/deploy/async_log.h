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
#include <cstdio>
#include <functional>
#include <thread>

namespace crane::deploy {

template <class Record>
class AsyncLog {
 public:
  using Format = std::function<void(std::FILE*, const Record&)>;
  // `file` may be null (nothing is logged); `capacity` records are allocated here, once.
  AsyncLog(std::FILE* file, size_t capacity, Format format)
      : file_(file), format_(std::move(format)), ring_(file ? capacity : 1) {
    if (file_) writer_ = std::thread([this] { Drain(); });
  }
  ~AsyncLog() {
    if (!file_) return;
    done_ = true;  // the writer sees it within its 20 ms wait, drains the rest and ends
    writer_.join();
    std::fflush(file_);
  }
  AsyncLog(const AsyncLog&) = delete;
  AsyncLog& operator=(const AsyncLog&) = delete;

  // From the loop: never blocks, never allocates.
  void Push(const Record& r) {
    if (!file_) return;
    if (!ring_.try_enqueue(r)) dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  long dropped() const { return dropped_.load(); }
  bool enabled() const { return file_ != nullptr; }

 private:
  void Drain() {
    Record r;
    while (!done_.load()) {
      if (ring_.wait_dequeue_timed(r, 20000)) format_(file_, r);  // [us]
    }
    while (ring_.try_dequeue(r)) format_(file_, r);  // what the loop pushed before it ended
  }

  std::FILE* file_;
  Format format_;
  moodycamel::BlockingReaderWriterCircularBuffer<Record> ring_;
  std::thread writer_;
  std::atomic<bool> done_{false};
  std::atomic<long> dropped_{0};
};

}  // namespace crane::deploy
