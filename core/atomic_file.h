// Output written under a temporary name (path + ".tmp") and renamed to its
// own when complete, so that a failed or interrupted run leaves no broken
// file. Errors are messages naming the file and the system's reason
// (core/errors.h IoMessage); the *OrThrow forms throw them as IoError.
#pragma once

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <iterator>
#include <string>
#include <string_view>
#include <utility>

#include "core/errors.h"

namespace crane::io {

class AtomicFile {
 public:
  // path "" : no file (get() is null). keep_partial: a file destroyed before
  // Commit is still renamed into place (logs, which should survive a crash
  // of the run they record) instead of removed.
  explicit AtomicFile(std::string path, bool keep_partial = false)
      : path_(std::move(path)), tmp_(path_ + ".tmp"), keep_partial_(keep_partial) {
    if (!path_.empty()) {
      f_ = std::fopen(tmp_.c_str(), "w");
      if (!f_) open_error_ = IoMessage(tmp_, "write");
    }
  }
  ~AtomicFile() {
    if (!f_) return;
    if (keep_partial_) {
      Commit();
    } else {
      std::fclose(f_);
      std::remove(tmp_.c_str());
    }
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* get() const { return f_; }

  // Output that never throws (fmt::print would): the first failure is kept,
  // later output dropped, and Commit reports it with the file and the reason.
  void Write(std::string_view text) {
    if (!f_ || write_errno_) return;
    errno = 0;
    if (std::fwrite(text.data(), 1, text.size(), f_) != text.size()) write_errno_ = errno ? errno : EIO;
  }
  template <class... Args>
  void Print(fmt::format_string<Args...> format, Args&&... args) {
    if (!f_ || write_errno_) return;
    fmt::memory_buffer b;  // a line fits its inline storage: no allocation
    fmt::format_to(std::back_inserter(b), format, std::forward<Args>(args)...);
    Write(std::string_view(b.data(), b.size()));
  }
  // "" while every write went through, else "PATH.tmp: cannot write: REASON".
  std::string WriteError() const { return write_errno_ ? IoMessage(tmp_, "write", write_errno_) : ""; }
  // "" if the temporary file is open (or no file was asked for), else why not.
  std::string OpenError() const { return open_error_; }
  void OpenOrThrow() const {
    if (!open_error_.empty()) throw IoError(open_error_);
  }

  // Flushes, closes, renames; "" on success, else the message (the temporary is removed).
  std::string Commit() {
    if (!f_) return OpenError();
    if (write_errno_) {
      std::fclose(f_);
      f_ = nullptr;
      if (keep_partial_ && std::rename(tmp_.c_str(), path_.c_str()) == 0)
        return WriteError();  // what was written stays
      std::remove(tmp_.c_str());
      return WriteError();
    }
    errno = 0;
    const bool ok = std::fflush(f_) == 0 && !std::ferror(f_);
    const int write_errno = errno;
    const bool closed = std::fclose(f_) == 0;
    const int close_errno = errno;
    f_ = nullptr;
    if (!ok || !closed) {
      std::remove(tmp_.c_str());
      return IoMessage(tmp_, "write", !ok && write_errno ? write_errno : close_errno ? close_errno : EIO);
    }
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
      const int e = errno;
      std::remove(tmp_.c_str());
      return IoMessage(path_, "rename the finished file into place", e);
    }
    return "";
  }
  void CommitOrThrow() {
    if (const std::string e = Commit(); !e.empty()) throw IoError(e);
  }

 private:
  std::string path_, tmp_, open_error_;
  bool keep_partial_;
  std::FILE* f_ = nullptr;
  int write_errno_ = 0;
};

// The whole text at once; throws IoError naming the file and the reason.
inline void WriteFileAtomically(const std::string& path, const std::string& text) {
  AtomicFile f(path);
  f.OpenOrThrow();
  f.Write(text);
  f.CommitOrThrow();
}

// A log kept whatever ends the run (a fault, a signal, an exception); a path
// that cannot be written is an IoError (exit code 1). Unbuffered: each Write
// is one write(2), so a crash (SIGKILL) leaves PATH.tmp ending where the last
// Write did, never inside a line a stdio buffer had half sent.
struct KeptLog : AtomicFile {
  explicit KeptLog(const std::string& path) : AtomicFile(path, /*keep_partial=*/true) {
    OpenOrThrow();
    if (get()) std::setvbuf(get(), nullptr, _IONBF, 0);  // before any output
  }
};

}  // namespace crane::io
