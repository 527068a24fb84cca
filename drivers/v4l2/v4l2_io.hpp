#pragma once
// The system calls a V4L2 capture makes, behind a seam: the real ones in
// v4l2_io.cpp, a fake device implementing the ioctls in tests. Same signatures
// and errno conventions as the calls themselves.
#include <sys/types.h>

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace imp::drivers {

// What /dev holds for `imp devices`: the video nodes, and the stable links to them.
struct V4l2Nodes {
  std::vector<std::string> devices;                         // /dev/video*
  std::vector<std::pair<std::string, std::string>> links;  // /dev/v4l/by-{id,path}/... -> /dev/videoN
};

class V4l2Io {
 public:
  virtual ~V4l2Io() = default;
  virtual int open(const char* path) = 0;  // O_RDWR | O_NONBLOCK | O_CLOEXEC
  virtual int close(int fd) = 0;
  virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
  virtual void* mmap(std::size_t length, int fd, off_t offset) = 0;  // MAP_FAILED on error
  virtual int munmap(void* addr, std::size_t length) = 0;
  virtual int poll(int fd, int timeoutMs) = 0;  // > 0: a buffer is ready
  virtual V4l2Nodes listNodes() = 0;
};

std::shared_ptr<V4l2Io> systemV4l2Io();

}  // namespace imp::drivers
