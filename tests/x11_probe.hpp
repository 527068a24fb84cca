#pragma once
// What a person at the X server would see, for the egl-window tests: a second X
// connection that finds the test's window by title, reads its pixels, resizes it and
// closes it the way a window manager does. Kept apart so Xlib's macros (Status, None,
// Bool) stay out of the test file.
#include <cstdint>
#include <optional>
#include <string>

namespace imp::test {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

class X11Probe {
 public:
  explicit X11Probe(const std::string& display);
  X11Probe(const X11Probe&) = delete;
  X11Probe& operator=(const X11Probe&) = delete;
  ~X11Probe();
  bool connected() const { return x_ != nullptr; }

  // The top-level window with this WM_NAME; false if there is none (yet).
  bool find(const std::string& title);
  std::optional<Rgb> pixel(int x, int y);
  void resize(int width, int height);
  // The ClientMessage WM_PROTOCOLS / WM_DELETE_WINDOW that a window manager sends.
  void requestClose();

 private:
  void* x_ = nullptr;  // ::Display*
  unsigned long window_ = 0;
};

}  // namespace imp::test
