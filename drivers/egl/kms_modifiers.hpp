#pragma once
// Which buffer layout the egl-kms surface is made with, as kmscube does it: the
// primary plane of the chosen CRTC (drm-atomic.c get_plane_id), the modifiers its
// IN_FORMATS blob offers for XRGB8888 (drm_mode.h struct drm_format_modifier_blob),
// gbm_surface_create_with_modifiers with them (common.c init_gbm), and the plain
// gbm_surface_create wherever any of that is missing or refused. Without modifiers
// NVIDIA makes no GBM surface at all, and tiled buffers may be scanned out garbled.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "drivers/egl/kms_io.hpp"

namespace imp::drivers::egl {

// The modifiers `blob` (an IN_FORMATS property, drm_mode.h layout) lists for
// `format`, in blob order; an error when the blob is truncated or inconsistent.
Result<std::vector<std::uint64_t>> inFormatModifiers(std::span<const std::uint8_t> blob, std::uint32_t format);

// The primary plane that can feed `crtcId` (bit i of possible_crtcs is crtcs[i]);
// nullptr when there is none.
const KmsPlane* primaryPlaneFor(const KmsResources& resources, std::uint32_t crtcId);

struct SurfacePlan {
  std::vector<std::uint64_t> modifiers;  // empty: the plain path
  std::string reason;                    // why this path, for the log
};
SurfacePlan planSurface(const KmsResources& resources, std::uint32_t crtcId);

// Makes the GBM surface as planned; a refused modifier surface falls back to the plain
// one. Logs the path taken. True when the surface has explicit modifiers.
Result<bool> createScanoutSurface(KmsIo& io, const SurfacePlan& plan, int width, int height,
                                  const std::string& devicePath);

std::string modifierName(std::uint64_t modifier);  // "0x0100000000000001"

}  // namespace imp::drivers::egl
