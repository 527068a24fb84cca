#include "runtime/core/file_write.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace imp::files {
namespace {

// A temporary of this writer's own beside `path`, created exclusively: two writers of one
// path (the parallel sessions of imp study simulate keeping study.yaml) truncated each
// other's and the second rename found none ("cannot replace it: No such file or directory").
// O_EXCL refuses whatever is at the name, a planted link included.
Result<std::pair<int, std::string>> createTemporary(const std::string& path, const std::string& extension = "") {
  static std::atomic<unsigned> serial{0};
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(serial++) + extension;
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) return fail(ErrorCode::Io, path + ": cannot write: " + writeFailureReason(tmp, errno));
  return std::pair{fd, tmp};
}

Status putInPlace(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) == 0) return {};
  const int e = errno;
  ::unlink(tmp.c_str());
  return fail(ErrorCode::Io, path + ": cannot replace it: " + std::strerror(e));
}

}  // namespace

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

Status writeAtomically(const std::string& path, std::string_view text, Sync sync) {
  auto tmp = createTemporary(path);
  if (!tmp) return std::unexpected(tmp.error());
  const auto [fd, name] = *tmp;
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(name.c_str());
      return fail(ErrorCode::Io, path + ": cannot write: " + writeFailureReason(name, n < 0 ? e : ENOSPC));
    }
    done += static_cast<std::size_t>(n);
  }
  if ((sync == Sync::Yes && ::fsync(fd) != 0) || ::close(fd) != 0) {
    const int e = errno;
    ::unlink(name.c_str());
    return fail(ErrorCode::Io, path + ": cannot write: " + writeFailureReason(name, e));
  }
  return putInPlace(name, path);
}

Result<NewFile> NewFile::create(const std::string& path) {
  auto tmp = createTemporary(path);
  if (!tmp) return std::unexpected(tmp.error());
  if (auto s = putInPlace(tmp->second, path); !s) {
    ::close(tmp->first);
    return std::unexpected(s.error());
  }
  return NewFile(tmp->first, path);
}

Result<NewFile> NewFile::createUnplaced(const std::string& path) {
  auto tmp = createTemporary(path, std::filesystem::path(path).extension().string());
  if (!tmp) return std::unexpected(tmp.error());
  return NewFile(tmp->first, path, tmp->second);
}

Status NewFile::place() {
  if (temporary_.empty()) return {};
  // The name the library opened must still be our file, not a link put there since.
  struct stat ours {}, named {};
  if (::fstat(fd_, &ours) != 0 || ::lstat(temporary_.c_str(), &named) != 0 || ours.st_ino != named.st_ino ||
      ours.st_dev != named.st_dev)
    return fail(ErrorCode::Io, path_ + ": its temporary " + temporary_ + " was replaced while it was opened");
  auto placed = putInPlace(temporary_, path_);
  temporary_.clear();
  return placed;
}

NewFile::NewFile(NewFile&& other) noexcept
    : fd_(other.fd_), path_(std::move(other.path_)), temporary_(std::move(other.temporary_)) {
  other.fd_ = -1;
  other.temporary_.clear();
}

NewFile& NewFile::operator=(NewFile&& other) noexcept {
  if (this != &other) {
    this->~NewFile();
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    temporary_ = std::move(other.temporary_);
    other.fd_ = -1;
    other.temporary_.clear();
  }
  return *this;
}

NewFile::~NewFile() {
  if (!temporary_.empty()) ::unlink(temporary_.c_str());  // never placed: no file is left behind
  if (fd_ >= 0) ::close(fd_);
}

Status checkWritable(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  std::error_code ec;
  if (!fs::exists(dir, ec)) return fail(ErrorCode::NotFound, path + ": cannot write there: no folder " + dir.string());
  if (!fs::is_directory(dir, ec)) return fail(ErrorCode::InvalidArgument, path + ": cannot write there: " + dir.string() + " is not a folder");
  if (fs::is_directory(path, ec)) return fail(ErrorCode::InvalidArgument, path + ": is a folder, a file name expected");
  if (::access(dir.c_str(), W_OK) != 0)
    return fail(ErrorCode::Io, path + ": cannot write there: " + dir.string() + ": " + std::strerror(errno));
  return {};
}

}  // namespace imp::files
