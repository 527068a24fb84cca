#pragma once
// Which DRM card the egl-kms display opens. `device: auto` walks drmGetDevices2 as
// kmscube's find_drm_device (drm-common.c) does - devices with a primary node, in
// the kernel's order - but takes the first one with the wanted output connected, not
// merely the first that modesets: simpledrm or efifb may own card0 with the boot
// framebuffer while the HMD hangs off the GPU that probes later. An explicit path is
// opened as it is.
#include <string>

#include "drivers/egl/kms_io.hpp"

namespace imp::drivers::egl {

struct OpenedKmsDevice {
  std::string path;
  KmsResources resources;
};

// `wanted`: "auto" or a device path; `connector`: "auto" or a connector name, the
// output a card must have connected for "auto" to take it. `io` is left open on the
// device returned.
Result<OpenedKmsDevice> openKmsDevice(KmsIo& io, const std::string& wanted, const std::string& connector);

// The connector `wanted` ("auto": any) is connected and reports modes.
bool hasConnectedOutput(const KmsResources& resources, const std::string& wanted);

}  // namespace imp::drivers::egl
