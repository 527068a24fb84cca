#include "tests/x11_probe.hpp"

#include <X11/Xlib.h>
#include <X11/Xutil.h>

#include <cstring>

namespace imp::test {
namespace {

::Display* dpy(void* x) { return static_cast<::Display*>(x); }

// Shifts a masked channel down to 8 bits (TrueColor visuals of any depth).
std::uint8_t channel(unsigned long pixel, unsigned long mask) {
  if (mask == 0) return 0;
  int shift = 0;
  while (((mask >> shift) & 1u) == 0) ++shift;
  const unsigned long value = (pixel & mask) >> shift, max = mask >> shift;
  return static_cast<std::uint8_t>(value * 255 / max);
}

}  // namespace

X11Probe::X11Probe(const std::string& display) : x_(XOpenDisplay(display.c_str())) {}

X11Probe::~X11Probe() {
  if (x_ != nullptr) XCloseDisplay(dpy(x_));
}

bool X11Probe::find(const std::string& title) {
  window_ = 0;
  if (x_ == nullptr) return false;
  Window root = 0, parent = 0, *children = nullptr;
  unsigned count = 0;
  if (XQueryTree(dpy(x_), DefaultRootWindow(dpy(x_)), &root, &parent, &children, &count) == 0) return false;
  for (unsigned i = 0; i < count && window_ == 0; ++i) {
    char* name = nullptr;
    if (XFetchName(dpy(x_), children[i], &name) != 0 && name != nullptr) {
      if (title == name) window_ = children[i];
      XFree(name);
    }
  }
  if (children != nullptr) XFree(children);
  return window_ != 0;
}

std::optional<Rgb> X11Probe::pixel(int x, int y) {
  if (window_ == 0) return std::nullopt;
  XImage* image = XGetImage(dpy(x_), window_, x, y, 1, 1, AllPlanes, ZPixmap);
  if (image == nullptr) return std::nullopt;
  const unsigned long p = XGetPixel(image, 0, 0);
  const Rgb rgb{channel(p, image->red_mask), channel(p, image->green_mask), channel(p, image->blue_mask)};
  XDestroyImage(image);
  return rgb;
}

void X11Probe::resize(int width, int height) {
  XResizeWindow(dpy(x_), window_, static_cast<unsigned>(width), static_cast<unsigned>(height));
  XSync(dpy(x_), False);
}

void X11Probe::requestClose() {
  XEvent event;
  std::memset(&event, 0, sizeof event);
  event.xclient.type = ClientMessage;
  event.xclient.window = window_;
  event.xclient.message_type = XInternAtom(dpy(x_), "WM_PROTOCOLS", False);
  event.xclient.format = 32;
  event.xclient.data.l[0] = static_cast<long>(XInternAtom(dpy(x_), "WM_DELETE_WINDOW", False));
  event.xclient.data.l[1] = CurrentTime;
  XSendEvent(dpy(x_), window_, False, NoEventMask, &event);
  XSync(dpy(x_), False);
}

}  // namespace imp::test
