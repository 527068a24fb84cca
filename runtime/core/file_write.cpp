#include "runtime/core/file_write.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace imp::files {

std::string writeFailureReason(const std::string& path, int savedErrno) {
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  const auto space = std::filesystem::space(dir.empty() ? "." : dir, ec);
  if (savedErrno == ENOSPC || (!ec && space.available < 64 * 1024))
    return "the disk is full (" + std::to_string(ec ? 0 : space.available / 1024) + " KiB free on " +
           (dir.empty() ? std::string(".") : dir.string()) + ")";
  if (savedErrno != 0) return std::strerror(savedErrno);
  return "the write failed";
}

Status writeAtomically(const std::string& path, const std::string& text) {
  // A temporary of this writer's own: two writers of one path (the parallel sessions of
  // imp study simulate keeping study.yaml) truncated each other's and the second rename
  // found none ("cannot replace it: No such file or directory").
  static std::atomic<unsigned> serial{0};
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(serial++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return fail(ErrorCode::Io, path + ": cannot write: " + writeFailureReason(tmp, errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      return fail(ErrorCode::Io, path + ": cannot write: " + writeFailureReason(tmp, n < 0 ? e : ENOSPC));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    return fail(ErrorCode::Io, path + ": cannot write: " + writeFailureReason(tmp, e));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    return fail(ErrorCode::Io, path + ": cannot replace it: " + std::strerror(e));
  }
  return {};
}

}  // namespace imp::files
