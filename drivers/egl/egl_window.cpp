#include "drivers/egl/egl_window.hpp"

#include <cstdlib>
#include <mutex>

#include "drivers/egl/display_params.hpp"
#include "drivers/egl/surface_display.hpp"

// Xlib last: it defines macros (Status, None, Bool) that would rename our own names.
#include <X11/Xatom.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#undef Status

namespace imp::drivers::egl {
namespace {

// Xlib's default error handler exits the process. Protocol errors while the window is
// made (a visual the server refuses) are caught here and become an error value. The
// handler is process-wide, so it is only installed around creation, not kept.
thread_local int tCaughtXError = 0;
int catchXError(::Display*, XErrorEvent* event) {
  tCaughtXError = event->error_code;
  return 0;
}

class XErrorTrap {
 public:
  explicit XErrorTrap(::Display* x) : x_(x) {
    XSync(x_, False);
    tCaughtXError = 0;
    previous_ = XSetErrorHandler(&catchXError);
  }
  XErrorTrap(const XErrorTrap&) = delete;
  XErrorTrap& operator=(const XErrorTrap&) = delete;
  ~XErrorTrap() { XSetErrorHandler(previous_); }
  // The X error code of the first failed request since construction, 0 if none.
  int check() {
    XSync(x_, False);
    return tCaughtXError;
  }

 private:
  ::Display* x_;
  int (*previous_)(::Display*, XErrorEvent*) = nullptr;
};

// Xlib's default I/O error handler calls exit() itself, before any per-display exit
// handler runs. This one returns, so that each display's exit handler decides: ours
// marks the window lost, every other connection keeps Xlib's default exit.
int returnFromIoError(::Display*) { return 0; }
void installIoErrorHandler() {
  static std::once_flag once;
  std::call_once(once, [] { XSetIOErrorHandler(&returnFromIoError); });
}

struct WindowParams {
  int width = 1600, height = 600;
  bool fullscreen = false, vsync = true;
  std::string title = "IMP";
  std::string displayName;
};

class WindowDisplay final : public SurfaceDisplay {
 public:
  WindowDisplay(std::string name, WindowParams params) : SurfaceDisplay(std::move(name)), params_(std::move(params)) {}
  ~WindowDisplay() override {
    detach();  // the EGL surface and display go before the window and the connection
    if (x_ == nullptr) return;
    if (window_ != 0 && !lost_) XDestroyWindow(x_, window_);
    if (colormap_ != 0 && !lost_) XFreeColormap(x_, colormap_);
    XCloseDisplay(x_);
  }

  Status open(const ParamNode& p);

  std::string describe() const override {
    const SurfaceSize s = drawableSize();
    return "X11 window '" + params_.title + "' " + std::to_string(s.width) + "x" + std::to_string(s.height) + " on " +
           params_.displayName + (params_.fullscreen ? ", fullscreen" : "") + (params_.vsync ? ", vsync" : "");
  }

 protected:
  SurfaceSize drawableSize() const override {
    pumpEvents();
    return size_;
  }
  Status checkOutput() override {
    pumpEvents();
    if (lost_) return fail(ErrorCode::Disconnected, prefix() + "lost the connection to X display " + params_.displayName);
    if (closed_) return fail(ErrorCode::Disconnected, prefix() + "the window on " + params_.displayName + " was closed");
    return {};
  }
  std::string outputName() const override { return "X11 window on " + params_.displayName; }

 private:
  // Non-blocking: takes what the server sent since the last frame. Const because size()
  // is const and is exactly when the compositor needs the size to be current.
  void pumpEvents() const {
    if (x_ == nullptr || lost_) return;
    while (!lost_ && XPending(x_) > 0) {
      XEvent event;
      XNextEvent(x_, &event);
      switch (event.type) {
        case ConfigureNotify:
          size_ = {event.xconfigure.width, event.xconfigure.height};
          break;
        case ClientMessage:
          if (static_cast<Atom>(event.xclient.data.l[0]) == wmDelete_) closeWindow();
          break;
        case DestroyNotify:
          closed_ = true;
          break;
        default:
          break;
      }
    }
  }
  // The window manager asked; it disappears now, the frame loop learns at present().
  void closeWindow() const {
    closed_ = true;
    XUnmapWindow(x_, window_);
    XFlush(x_);
  }
  // Xlib calls exit() when the connection breaks unless this handler returns instead.
  static void onConnectionLost(::Display*, void* self) { static_cast<const WindowDisplay*>(self)->lost_ = true; }

  Status createWindow(EGLint visualId);

  WindowParams params_;
  ::Display* x_ = nullptr;
  Window window_ = 0;
  Colormap colormap_ = 0;
  Atom wmDelete_ = 0;
  mutable SurfaceSize size_;
  mutable bool closed_ = false;
  mutable bool lost_ = false;
};

Status WindowDisplay::open(const ParamNode& p) {
  x_ = XOpenDisplay(params_.displayName.c_str());
  if (x_ == nullptr)
    return keyError(p, "x11_display", "cannot open X display '" + params_.displayName + "'", ErrorCode::Disconnected);
  installIoErrorHandler();
  XSetIOErrorExitHandler(x_, &WindowDisplay::onConnectionLost, this);
  const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!hasExtension(clientExtensions, "EGL_KHR_platform_x11") && !hasExtension(clientExtensions, "EGL_EXT_platform_x11"))
    return fail(ErrorCode::Unsupported, prefix() + "EGL has no X11 platform (EGL_KHR_platform_x11)");
  auto context = std::make_unique<EglContext>();
  if (auto s = context->open(eglGetPlatformDisplay(EGL_PLATFORM_X11_KHR, x_, nullptr), EGL_WINDOW_BIT); !s)
    return fail(s.error().code, prefix() + "EGL on X display " + params_.displayName + ": " + s.error().message);
  EGLint visualId = 0;
  eglGetConfigAttrib(context->display(), context->config(), EGL_NATIVE_VISUAL_ID, &visualId);
  if (auto s = createWindow(visualId); !s) return s;
  // EGL 1.5: for X11 the native window is passed by address.
  EGLSurface surface = eglCreatePlatformWindowSurface(context->display(), context->config(), &window_, nullptr);
  if (surface == EGL_NO_SURFACE) return std::unexpected(eglFailure(prefix() + "eglCreatePlatformWindowSurface"));
  return attach(std::move(context), surface, params_.vsync);
}

Status WindowDisplay::createWindow(EGLint visualId) {
  XVisualInfo wanted{};
  wanted.visualid = static_cast<VisualID>(visualId);
  int count = 0;
  XVisualInfo* visual = XGetVisualInfo(x_, VisualIDMask, &wanted, &count);
  if (visual == nullptr || count == 0)
    return fail(ErrorCode::Unsupported, prefix() + "X display " + params_.displayName + " has no visual for the EGL config");
  const int screen = visual->screen;
  const Window root = RootWindow(x_, screen);
  if (params_.fullscreen) size_ = {DisplayWidth(x_, screen), DisplayHeight(x_, screen)};
  else size_ = {params_.width, params_.height};
  XErrorTrap trap(x_);
  colormap_ = XCreateColormap(x_, root, visual->visual, AllocNone);
  XSetWindowAttributes attributes{};
  attributes.colormap = colormap_;
  attributes.background_pixmap = None;  // no flash of background before the first frame
  attributes.border_pixel = 0;
  attributes.event_mask = StructureNotifyMask;
  window_ = XCreateWindow(x_, root, 0, 0, static_cast<unsigned>(size_.width), static_cast<unsigned>(size_.height), 0,
                          visual->depth, InputOutput, visual->visual, CWColormap | CWBackPixmap | CWBorderPixel | CWEventMask,
                          &attributes);
  XFree(visual);
  XStoreName(x_, window_, params_.title.c_str());
  const Atom utf8 = XInternAtom(x_, "UTF8_STRING", False);
  XChangeProperty(x_, window_, XInternAtom(x_, "_NET_WM_NAME", False), utf8, 8, PropModeReplace,
                  reinterpret_cast<const unsigned char*>(params_.title.data()), static_cast<int>(params_.title.size()));
  wmDelete_ = XInternAtom(x_, "WM_DELETE_WINDOW", False);
  XSetWMProtocols(x_, window_, &wmDelete_, 1);
  if (params_.fullscreen) {
    // Set before mapping, a window manager maps it fullscreen at once (EWMH).
    Atom state = XInternAtom(x_, "_NET_WM_STATE_FULLSCREEN", False);
    XChangeProperty(x_, window_, XInternAtom(x_, "_NET_WM_STATE", False), XA_ATOM, 32, PropModeReplace,
                    reinterpret_cast<unsigned char*>(&state), 1);
  }
  XMapWindow(x_, window_);
  if (const int code = trap.check(); code != 0) {
    char text[128] = {};
    XGetErrorText(x_, code, text, sizeof text);
    return fail(ErrorCode::Io, prefix() + "X display " + params_.displayName + " refused the window: " + text);
  }
  return {};
}

Result<WindowParams> parseWindowParams(const ParamNode& p) {
  if (auto s = p.checkKeys({"backend", "required", "width", "height", "fullscreen", "title", "vsync", "x11_display"}); !s)
    return std::unexpected(s.error());
  WindowParams params;
  auto width = sizeParam(p, "width", params.width);
  if (!width) return std::unexpected(width.error());
  auto height = sizeParam(p, "height", params.height);
  if (!height) return std::unexpected(height.error());
  auto fullscreen = p.getOr<bool>("fullscreen", params.fullscreen);
  if (!fullscreen) return std::unexpected(fullscreen.error());
  auto title = p.getOr<std::string>("title", params.title);
  if (!title) return std::unexpected(title.error());
  auto vsync = p.getOr<bool>("vsync", params.vsync);
  if (!vsync) return std::unexpected(vsync.error());
  const char* env = std::getenv("DISPLAY");
  auto displayName = p.getOr<std::string>("x11_display", env != nullptr ? env : "");
  if (!displayName) return std::unexpected(displayName.error());
  if (displayName->empty())
    return keyError(p, "x11_display", "no X display: x11_display is not set and $DISPLAY is empty", ErrorCode::Disconnected);
  return WindowParams{*width, *height, *fullscreen, *vsync, *title, *displayName};
}

}  // namespace

Result<std::unique_ptr<Display>> createWindowDisplay(const DeviceRequest& request) {
  auto params = parseWindowParams(request.params);
  if (!params) return std::unexpected(params.error());
  auto display = std::make_unique<WindowDisplay>(request.name, std::move(*params));
  if (auto s = display->open(request.params); !s) return std::unexpected(s.error());
  return std::unique_ptr<Display>(std::move(display));
}

}  // namespace imp::drivers::egl
