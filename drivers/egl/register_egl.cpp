#include "drivers/egl/register_egl.hpp"

#include "drivers/egl/egl_kms.hpp"
#ifdef IMP_EGL_HAVE_X11
#include "drivers/egl/egl_window.hpp"
#endif

namespace imp::drivers {

#ifndef IMP_EGL_HAVE_KMS
std::unique_ptr<egl::KmsIo> egl::systemKmsIo() { return nullptr; }
#endif

void registerEglDisplays(DeviceRegistry& registry, std::function<std::unique_ptr<egl::KmsIo>()> kmsIo) {
#ifdef IMP_EGL_HAVE_X11
  registry.add<Display>("egl-window", &egl::createWindowDisplay);
#else
  // Registered all the same: "built without X11" says more than "unknown backend".
  registry.add<Display>("egl-window", [](const DeviceRequest&) -> Result<std::unique_ptr<Display>> {
    return fail(ErrorCode::Unsupported, "egl-window: this build has no X11 support (libx11-dev was missing)");
  });
#endif
  registry.add<Display>("egl-kms", [kmsIo](const DeviceRequest& request) {
    return egl::createKmsDisplay(request, kmsIo ? kmsIo() : nullptr);
  });
}

}  // namespace imp::drivers
