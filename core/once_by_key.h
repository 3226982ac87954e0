// A value computed once per key by the first thread that asks for it, while the others that ask for
// the same key wait for it (a batch's reference runs and self-calibrations). An exception thrown by
// the computation reaches every thread that waits for that key.
#pragma once

#include <exception>
#include <future>
#include <map>
#include <mutex>
#include <string>

namespace crane {

template <class T>
class OnceByKey {
 public:
  // The value for `key`: make() on the first call, the same value (or exception) on every later one.
  template <class Make>
  T Get(const std::string& key, Make&& make) {
    std::promise<T> mine;
    std::shared_future<T> f;
    bool run_it = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = values_.find(key);
      if (it == values_.end()) {
        f = values_.emplace(key, mine.get_future().share()).first->second;
        run_it = true;
      } else {
        f = it->second;
      }
    }
    if (run_it) {
      try {
        mine.set_value(make());
      } catch (...) {
        mine.set_exception(std::current_exception());
      }
    }
    return f.get();
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_future<T>> values_;
};

}  // namespace crane
