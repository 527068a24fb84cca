#include "drivers/egl/kms_scanout.hpp"

#include <string>

#include "drivers/egl/kms_modifiers.hpp"
#include "runtime/core/log.hpp"

namespace imp::drivers::egl {

Result<std::uint32_t> KmsScanout::framebufferFor(KmsBuffer buffer) {
  // GBM cycles through a few buffers; each gets its framebuffer once, not per frame.
  if (const std::uint32_t cached = io_.cachedFramebuffer(buffer); cached != 0) return cached;
  const KmsBufferLayout layout = io_.bufferLayout(buffer);
  // A buffer with no explicit modifier (DRM_FORMAT_MOD_INVALID) has nothing for the
  // modifier call to carry: kmscube sets DRM_MODE_FB_MODIFIERS only with one.
  if (target_.modifiers && layout.modifier != kModifierInvalid) {
    if (auto fb = io_.addFramebuffer(layout, true); fb) {
      io_.cacheFramebuffer(buffer, *fb);
      return fb;
    } else {
      // kmscube's drm_fb_get_from_bo: "Modifiers failed!", then drmModeAddFB2.
      log::get("egl")->warn("egl-kms: drmModeAddFB2WithModifiers (modifier {}) failed: {}; using drmModeAddFB2",
                            modifierName(layout.modifier), fb.error().message);
      target_.modifiers = false;
    }
  }
  auto fb = io_.addFramebuffer(layout, false);
  if (!fb) return fb;
  io_.cacheFramebuffer(buffer, *fb);
  return fb;
}

Status KmsScanout::finishPendingFlip() {
  if (pending_ == nullptr) return {};
  auto flipped = io_.waitForFlip(flipTimeoutMs_);
  if (!flipped) return std::unexpected(flipped.error());
  if (!*flipped)
    return fail(ErrorCode::Timeout, "page flip did not complete within " + std::to_string(flipTimeoutMs_) + " ms");
  if (shown_ != nullptr) io_.releaseBuffer(shown_);
  shown_ = pending_;
  pending_ = nullptr;
  return {};
}

Status KmsScanout::showFrontBuffer() {
  if (pending_ != nullptr) return fail(ErrorCode::InvalidState, "a page flip is still pending");
  KmsBuffer buffer = io_.lockFrontBuffer();
  if (buffer == nullptr) return fail(ErrorCode::Io, "gbm_surface_lock_front_buffer failed");
  auto fb = framebufferFor(buffer);
  if (!fb) {
    io_.releaseBuffer(buffer);
    return std::unexpected(fb.error());
  }
  if (!crtcSet_) {
    // The first frame is a modeset: SetCrtc shows it synchronously, no flip event.
    if (auto s = io_.setCrtc(target_.crtcId, *fb, target_.connectorId, target_.mode); !s) {
      io_.releaseBuffer(buffer);
      return s;
    }
    crtcSet_ = true;
    if (shown_ != nullptr) io_.releaseBuffer(shown_);
    shown_ = buffer;
    return {};
  }
  const bool async = !vsync_ && asyncWorks_;
  Status flip = io_.pageFlip(target_.crtcId, *fb, async);
  if (!flip && async) {
    // Not every driver flips asynchronously; a synced flip still shows the frame.
    asyncWorks_ = false;
    flip = io_.pageFlip(target_.crtcId, *fb, false);
  }
  if (!flip) {
    io_.releaseBuffer(buffer);
    return flip;
  }
  pending_ = buffer;
  return finishPendingFlip();
}

void KmsScanout::stop() {
  const bool flipped = pending_ == nullptr || finishPendingFlip().has_value();
  // Put the console (or whatever was there) back before letting go of the buffers
  // that are on screen, so none is released while it is scanned out.
  if (crtcSet_) io_.restoreCrtc();
  if (!flipped) io_.releaseBuffer(pending_);  // the surface goes away; the flip never came
  pending_ = nullptr;
  if (shown_ != nullptr) io_.releaseBuffer(shown_);
  shown_ = nullptr;
  crtcSet_ = false;
}

}  // namespace imp::drivers::egl
