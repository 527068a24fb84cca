#include "drivers/v4l2/v4l2_io.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>

namespace imp::drivers {
namespace {

namespace fs = std::filesystem;

// A folder's entries; none when it is absent (no camera ever plugged in: no /dev/v4l).
std::vector<fs::path> entries(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) out.push_back(it->path());
  return out;
}

class SystemV4l2Io final : public V4l2Io {
 public:
  int open(const char* path) override { return ::open(path, O_RDWR | O_NONBLOCK | O_CLOEXEC); }
  int close(int fd) override { return ::close(fd); }
  int ioctl(int fd, unsigned long request, void* arg) override {
    int r;
    do r = ::ioctl(fd, request, arg);
    while (r == -1 && errno == EINTR);
    return r;
  }
  void* mmap(std::size_t length, int fd, off_t offset) override {
    return ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED, fd, offset);
  }
  int munmap(void* addr, std::size_t length) override { return ::munmap(addr, length); }
  int poll(int fd, int timeoutMs) override {
    pollfd p{fd, POLLIN, 0};
    int r;
    do r = ::poll(&p, 1, timeoutMs);
    while (r == -1 && errno == EINTR);
    return r;
  }
  V4l2Nodes listNodes() override {
    V4l2Nodes out;
    for (const fs::path& p : entries("/dev"))
      if (p.filename().string().starts_with("video")) out.devices.push_back(p.string());
    // udev's stable names: the ones a rig config should use (they survive replugging).
    for (const char* dir : {"/dev/v4l/by-id", "/dev/v4l/by-path"})
      for (const fs::path& link : entries(dir)) {
        std::error_code ec;
        const fs::path target = fs::weakly_canonical(link, ec);
        if (!ec) out.links.emplace_back(link.string(), target.string());
      }
    return out;
  }
};

}  // namespace

std::shared_ptr<V4l2Io> systemV4l2Io() { return std::make_shared<SystemV4l2Io>(); }

}  // namespace imp::drivers
