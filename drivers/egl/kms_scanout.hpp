#pragma once
// The buffer sequence behind each egl-kms frame, after eglSwapBuffers: lock the GBM
// front buffer, find or make its DRM framebuffer, set the CRTC on the first frame and
// page-flip on every later one, wait for the flip, then release the buffer that was on
// screen before. A buffer is released only once it has left the screen, or GBM would
// hand it back for drawing while it is still scanned out.
#include "drivers/egl/kms_io.hpp"

namespace imp::drivers::egl {

struct KmsTarget {
  std::uint32_t crtcId = 0;
  std::uint32_t connectorId = 0;
  KmsMode mode;
  // The surface was made with explicit modifiers: framebuffers then carry them
  // (drmModeAddFB2WithModifiers), as kmscube's drm_fb_get_from_bo does.
  bool modifiers = false;
};

class KmsScanout {
 public:
  // `vsync` false flips asynchronously (tearing, no wait for vblank) where the
  // driver can, else falls back to a vblank-synced flip.
  KmsScanout(KmsIo& io, KmsTarget target, bool vsync, int flipTimeoutMs = 1000)
      : io_(io), target_(target), vsync_(vsync), flipTimeoutMs_(flipTimeoutMs) {}
  KmsScanout(const KmsScanout&) = delete;
  KmsScanout& operator=(const KmsScanout&) = delete;

  // Call before eglSwapBuffers: a flip that timed out must complete before GBM is
  // asked for another buffer. Timeout (frame dropped) if it still does not.
  Status finishPendingFlip();
  // Call after eglSwapBuffers.
  Status showFrontBuffer();
  // Waits for a pending flip, restores the CRTC saved before the first frame and
  // releases every buffer held; the next frame sets the CRTC again.
  void stop();

  bool crtcSet() const { return crtcSet_; }
  bool asyncFlipsWork() const { return asyncWorks_; }
  // False once drmModeAddFB2WithModifiers was refused and drmModeAddFB2 taken instead.
  bool framebufferModifiers() const { return target_.modifiers; }

 private:
  Result<std::uint32_t> framebufferFor(KmsBuffer buffer);

  KmsIo& io_;
  KmsTarget target_;
  bool vsync_;
  int flipTimeoutMs_;
  bool crtcSet_ = false;
  bool asyncWorks_ = true;
  KmsBuffer shown_ = nullptr;    // on screen now
  KmsBuffer pending_ = nullptr;  // flip queued, not yet on screen
};

}  // namespace imp::drivers::egl
