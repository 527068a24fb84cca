#pragma once
// Writing the station's files so that a failure says why, never leaves half a file and
// never writes through a link: every file is a new inode of our own, created with
// O_CREAT|O_EXCL (which refuses a link at the name), that takes the final name by
// rename() - and rename() replaces a link at the name, never its target. A full disk is
// named as such, with what is free.
#include <string>
#include <string_view>

#include "hal/result.hpp"

namespace imp::files {

// Whether the new file is flushed to the disk before it takes the name: result files yes,
// the per-frame images of a recording no (a crash loses the frames after the last sync,
// never a whole file).
enum class Sync { Yes, No };

// The whole of `text` at `path`, atomically: a reader sees the old file or the new one.
Status writeAtomically(const std::string& path, std::string_view text, Sync sync = Sync::Yes);

// A file written as it goes (a video, a CSV log): created as a temporary of our own and put
// at `path` at once, replacing what was there (a link too, not its target). `openPath()`
// names the open file for libraries that open by name (OpenCV's writers, std::ofstream):
// /proc/self/fd/N, which is this very file whatever happens to `path` later.
//
// createUnplaced is for a library that opens by a name it checks (OpenCV's AVI writer wants
// one ending in .avi): the file stays at its temporary name, which ends in `path`'s
// extension and is what openPath() names, until place() - called once the library has it
// open - renames it to `path`.
class NewFile {
 public:
  static Result<NewFile> create(const std::string& path);
  static Result<NewFile> createUnplaced(const std::string& path);
  Status place();
  NewFile(NewFile&& other) noexcept;
  NewFile& operator=(NewFile&& other) noexcept;
  NewFile(const NewFile&) = delete;
  NewFile& operator=(const NewFile&) = delete;
  ~NewFile();

  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  std::string openPath() const { return temporary_.empty() ? "/proc/self/fd/" + std::to_string(fd_) : temporary_; }

 private:
  NewFile(int fd, std::string path, std::string temporary = "")
      : fd_(fd), path_(std::move(path)), temporary_(std::move(temporary)) {}
  int fd_ = -1;
  std::string path_;
  std::string temporary_;  // while unplaced
};

// Whether a file can be written at `path` - its folder exists and is writable, and `path`
// is not a folder - said before any work whose result would go there is done.
Status checkWritable(const std::string& path);

// Why writing `path` just failed: errno's reason, or that its file system is full.
std::string writeFailureReason(const std::string& path, int savedErrno);

}  // namespace imp::files
