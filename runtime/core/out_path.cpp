#include "runtime/core/out_path.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace imp::files {

namespace fs = std::filesystem;

std::string notUnderOut(const std::string& path) {
  if (path.empty()) return "is empty; a path relative to --out expected";
  const fs::path p(path);
  if (p.has_root_path()) return "'" + path + "' is not relative: it must be a relative path under --out";
  for (const fs::path& part : p)
    if (part == "..") return "'" + path + "' has a '..' component: it must be a relative path under --out";
  return "";
}

std::string underOut(const std::string& outDir, const std::string& path) {
  return (fs::path(outDir.empty() ? "." : outDir) / path).lexically_normal().string();
}

Status checkResolvesUnder(const std::string& outDir, const std::string& dir, const std::string& what) {
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(outDir.empty() ? "." : outDir, ec);
  if (ec) return fail(ErrorCode::Io, what + ": cannot resolve --out " + outDir + ": " + ec.message());
  const fs::path resolved = fs::weakly_canonical(dir, ec);
  if (ec) return fail(ErrorCode::Io, what + ": cannot resolve " + dir + ": " + ec.message());
  const fs::path rel = resolved.lexically_relative(root);
  if (rel.empty() || *rel.begin() == "..")
    return fail(ErrorCode::InvalidArgument, what + ": " + dir + " resolves to " + resolved.string() +
                                                ", outside --out " + root.string() + " (a link?)");
  return {};
}

namespace {

// The folder `name` in the open folder `parent`, made if it is not there and opened without
// following a link; on failure -1 and why, naming `at`.
int openFolderAt(int parent, const fs::path& name, const std::string& at, Error& why) {
  if (name == "..") {
    why = {ErrorCode::InvalidArgument, at + ": a '..' component is refused"};
    return -1;
  }
  if (::mkdirat(parent, name.c_str(), 0775) != 0 && errno != EEXIST) {
    why = {ErrorCode::Io, at + ": cannot create the folder: " + std::strerror(errno)};
    return -1;
  }
  const int fd = ::openat(parent, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd >= 0) return fd;
  const int e = errno;
  struct stat st {};
  // O_DIRECTORY with O_NOFOLLOW refuses a link as ENOTDIR or ELOOP: lstat tells which it was.
  if (::fstatat(parent, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode))
    why = {ErrorCode::InvalidArgument, at + ": is a link; a folder the station writes into is never reached through one"};
  else if (e == ENOTDIR)
    why = {ErrorCode::InvalidArgument, at + ": is not a folder"};
  else
    why = {ErrorCode::Io, at + ": cannot open the folder: " + std::strerror(e)};
  return -1;
}

}  // namespace

Status createFoldersNoFollow(const std::string& base, const std::string& relative) {
  std::error_code ec;
  fs::create_directories(base, ec);
  if (ec) return fail(ErrorCode::Io, base + ": cannot create the folder: " + ec.message());
  int fd = ::open(base.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return fail(ErrorCode::Io, base + ": cannot open the folder: " + std::strerror(errno));
  std::string at = base;
  for (const fs::path& part : fs::path(relative)) {
    if (part.empty() || part == ".") continue;
    at += "/" + part.string();
    Error why;
    const int next = openFolderAt(fd, part, at, why);
    ::close(fd);
    if (next < 0) return std::unexpected(why);
    fd = next;
  }
  ::close(fd);
  return {};
}

}  // namespace imp::files
