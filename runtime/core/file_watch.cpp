#include "runtime/core/file_watch.hpp"

#include <sys/inotify.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace imp {

Result<FileWatch> FileWatch::watch(const std::string& path) {
  const std::filesystem::path p = std::filesystem::absolute(path);
  const int fd = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (fd < 0) return fail(ErrorCode::Io, path + ": inotify: " + std::strerror(errno));
  // The folder, not the file: a rename over the file replaces the inode a file watch
  // would follow.
  const std::string dir = p.parent_path().string();
  if (inotify_add_watch(fd, dir.c_str(), IN_CLOSE_WRITE | IN_MOVED_TO | IN_CREATE | IN_DELETE) < 0) {
    const int e = errno;
    ::close(fd);
    return fail(ErrorCode::Io, dir + ": cannot watch for a changed " + p.filename().string() + ": " + std::strerror(e));
  }
  return FileWatch(fd, p.string(), p.filename().string());
}

FileWatch::FileWatch(FileWatch&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)), name_(std::move(o.name_)) {
  o.fd_ = -1;
}

FileWatch& FileWatch::operator=(FileWatch&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_, path_ = std::move(o.path_), name_ = std::move(o.name_);
    o.fd_ = -1;
  }
  return *this;
}

FileWatch::~FileWatch() {
  if (fd_ >= 0) ::close(fd_);
}

bool FileWatch::changed() {
  bool hit = false;
  alignas(inotify_event) char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n <= 0) break;  // EAGAIN: drained
    for (ssize_t off = 0; off < n;) {
      const auto* ev = reinterpret_cast<const inotify_event*>(buf + off);
      if (ev->len > 0 && name_ == ev->name) hit = true;
      off += static_cast<ssize_t>(sizeof(inotify_event) + ev->len);
    }
  }
  return hit;
}

}  // namespace imp
