// Output written under a temporary name (path + ".tmp") and renamed to its
// own when complete, so that a failed or interrupted run leaves no broken
// file. Errors are returned as messages naming the file; callers throw
// their own kind.
#pragma once

#include <cstdio>
#include <string>

#include "core/errors.h"

namespace crane::io {

class AtomicFile {
 public:
  // path "" : no file (get() is null). keep_partial: a file destroyed before
  // Commit is still renamed into place (logs, which should survive a crash
  // of the run they record) instead of removed.
  explicit AtomicFile(std::string path, bool keep_partial = false)
      : path_(std::move(path)), tmp_(path_ + ".tmp"), keep_partial_(keep_partial) {
    if (!path_.empty()) f_ = std::fopen(tmp_.c_str(), "w");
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
  // "" if the temporary file is open (or no file was asked for), else why not.
  std::string OpenError() const { return path_.empty() || f_ ? "" : tmp_ + ": cannot write"; }

  // Flushes, closes, renames; "" on success, else the message (the temporary is removed).
  std::string Commit() {
    if (!f_) return OpenError();
    const bool ok = std::fflush(f_) == 0 && !std::ferror(f_);
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    if (!ok || !closed) {
      std::remove(tmp_.c_str());
      return tmp_ + ": cannot write";
    }
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
      std::remove(tmp_.c_str());
      return path_ + ": cannot write";
    }
    return "";
  }

 private:
  std::string path_, tmp_;
  bool keep_partial_;
  std::FILE* f_ = nullptr;
};

// The whole text at once; "" on success, else the message.
inline std::string WriteFileAtomically(const std::string& path, const std::string& text) {
  AtomicFile f(path);
  if (!f.get()) return f.OpenError();
  if (std::fwrite(text.data(), 1, text.size(), f.get()) != text.size()) return path + ".tmp: cannot write";
  return f.Commit();
}

// A log kept whatever ends the run (a fault, a signal, an exception); a path
// that cannot be written is bad input (InputError, exit code 2).
struct KeptLog : AtomicFile {
  explicit KeptLog(const std::string& path) : AtomicFile(path, /*keep_partial=*/true) {
    if (!OpenError().empty()) throw InputError(OpenError());
  }
  std::FILE* f = get();
};

}  // namespace crane::io
