#include "drivers/egl/kms_modifiers.hpp"

#include <cinttypes>
#include <cstdio>
#include <cstring>

#include "runtime/core/log.hpp"

namespace imp::drivers::egl {
namespace {

// drm_mode.h, struct drm_format_modifier_blob: six __u32 (version, flags,
// count_formats, formats_offset, count_modifiers, modifiers_offset), then __u32
// formats[] and struct drm_format_modifier { __u64 formats; __u32 offset, pad;
// __u64 modifier; } at the offsets given. kms_io.cpp checks these sizes against the
// kernel's header; here they are spelled out so the parser is tested without it.
constexpr std::size_t kBlobHeaderBytes = 24;
constexpr std::size_t kModifierEntryBytes = 24;
constexpr std::uint32_t kBlobVersion = 1;  // FORMAT_BLOB_CURRENT

template <typename T>
T readAt(std::span<const std::uint8_t> blob, std::size_t offset) {
  T value;
  std::memcpy(&value, blob.data() + offset, sizeof value);  // the blob is not aligned for us
  return value;
}

bool fits(std::span<const std::uint8_t> blob, std::uint64_t offset, std::uint64_t count, std::uint64_t size) {
  return offset <= blob.size() && count <= (blob.size() - offset) / size;
}

}  // namespace

std::string modifierName(std::uint64_t modifier) {
  char text[24];
  std::snprintf(text, sizeof text, "0x%016" PRIx64, modifier);
  return text;
}

Result<std::vector<std::uint64_t>> inFormatModifiers(std::span<const std::uint8_t> blob, std::uint32_t format) {
  if (blob.size() < kBlobHeaderBytes)
    return fail(ErrorCode::InvalidArgument, "IN_FORMATS blob of " + std::to_string(blob.size()) + " bytes has no header");
  const auto version = readAt<std::uint32_t>(blob, 0);
  const auto countFormats = readAt<std::uint32_t>(blob, 8);
  const auto formatsOffset = readAt<std::uint32_t>(blob, 12);
  const auto countModifiers = readAt<std::uint32_t>(blob, 16);
  const auto modifiersOffset = readAt<std::uint32_t>(blob, 20);
  // A later version may only append (drm_mode.h keeps the layout); an older one is not defined.
  if (version < kBlobVersion) return fail(ErrorCode::InvalidArgument, "IN_FORMATS blob version " + std::to_string(version));
  if (!fits(blob, formatsOffset, countFormats, 4) || !fits(blob, modifiersOffset, countModifiers, kModifierEntryBytes))
    return fail(ErrorCode::InvalidArgument, "IN_FORMATS blob: its format or modifier list runs past its end");
  std::uint32_t index = 0;
  while (index < countFormats && readAt<std::uint32_t>(blob, formatsOffset + 4u * index) != format) ++index;
  std::vector<std::uint64_t> out;
  if (index == countFormats) return out;
  for (std::uint32_t m = 0; m < countModifiers; ++m) {
    const std::size_t at = modifiersOffset + kModifierEntryBytes * m;
    const auto formats = readAt<std::uint64_t>(blob, at);
    const auto offset = readAt<std::uint32_t>(blob, at + 8);
    // Each entry covers the 64 formats from `offset` on, one bit each.
    if (index < offset || index - offset >= 64) continue;
    if ((formats >> (index - offset)) & 1u) out.push_back(readAt<std::uint64_t>(blob, at + 16));
  }
  return out;
}

const KmsPlane* primaryPlaneFor(const KmsResources& resources, std::uint32_t crtcId) {
  std::size_t crtcIndex = 0;
  while (crtcIndex < resources.crtcs.size() && resources.crtcs[crtcIndex] != crtcId) ++crtcIndex;
  if (crtcIndex == resources.crtcs.size() || crtcIndex >= 32) return nullptr;
  for (const KmsPlane& plane : resources.planes)
    if (plane.primary && (plane.possibleCrtcs & (1u << crtcIndex)) != 0) return &plane;
  return nullptr;
}

SurfacePlan planSurface(const KmsResources& resources, std::uint32_t crtcId) {
  // Modifiers a framebuffer could not be made with are no use: without the cap,
  // drmModeAddFB2WithModifiers fails (the kernel's drm_mode_addfb2 checks it).
  if (!resources.addFb2Modifiers) return {{}, "the driver lacks DRM_CAP_ADDFB2_MODIFIERS"};
  const KmsPlane* plane = primaryPlaneFor(resources, crtcId);
  if (plane == nullptr) return {{}, "no primary plane found for CRTC " + std::to_string(crtcId)};
  const std::string name = "primary plane " + std::to_string(plane->id);
  if (plane->inFormats.empty()) return {{}, name + " has no IN_FORMATS"};
  auto modifiers = inFormatModifiers(plane->inFormats, kScanoutFormat);
  if (!modifiers) return {{}, name + ": " + modifiers.error().message};
  // An IN_FORMATS entry of DRM_FORMAT_MOD_INVALID means "no explicit layout": drop it.
  std::erase(*modifiers, kModifierInvalid);
  if (modifiers->empty()) return {{}, name + " offers no modifier for XRGB8888"};
  return {std::move(*modifiers), name + "'s IN_FORMATS"};
}

Result<bool> createScanoutSurface(KmsIo& io, const SurfacePlan& plan, int width, int height,
                                  const std::string& devicePath) {
  auto log = log::get("egl");
  if (!plan.modifiers.empty()) {
    std::string list;
    for (std::uint64_t m : plan.modifiers) list += (list.empty() ? "" : ", ") + modifierName(m);
    auto made = io.createSurface(width, height, plan.modifiers);
    if (made) {
      log->info("egl-kms {}: GBM surface with modifiers from {} ({})", devicePath, plan.reason, list);
      return true;
    }
    // kmscube falls back the same way; Mesa drivers without modifier support refuse here.
    log->warn("egl-kms {}: gbm_surface_create_with_modifiers ({}) failed: {}; using gbm_surface_create", devicePath,
              list, made.error().message);
  } else {
    log->info("egl-kms {}: plain GBM surface and drmModeAddFB2 ({})", devicePath, plan.reason);
  }
  if (auto made = io.createSurface(width, height, {}); !made) return std::unexpected(made.error());
  return false;
}

}  // namespace imp::drivers::egl
