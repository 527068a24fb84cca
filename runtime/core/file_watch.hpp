#pragma once
// Whether a file was replaced or rewritten since the last look, through inotify on its
// folder - an engineer re-exporting an FMU writes a new file or renames one over the
// old. The daemon asks at each session start, never mid-session, so a participant's
// session runs on one model from its first frame to its last.
#include <string>

#include "hal/result.hpp"

namespace imp {

class FileWatch {
 public:
  static Result<FileWatch> watch(const std::string& path);
  FileWatch(FileWatch&& other) noexcept;
  FileWatch& operator=(FileWatch&& other) noexcept;
  FileWatch(const FileWatch&) = delete;
  FileWatch& operator=(const FileWatch&) = delete;
  ~FileWatch();

  // True when the file was written, created, renamed onto or deleted since the last call.
  // Never blocks.
  bool changed();
  const std::string& path() const { return path_; }

 private:
  FileWatch(int fd, std::string path, std::string name) : fd_(fd), path_(std::move(path)), name_(std::move(name)) {}
  int fd_ = -1;
  std::string path_, name_;
};

}  // namespace imp
