// The real KmsIo: the only code that calls libdrm and libgbm.
#include "drivers/egl/kms_io.hpp"

#include <fcntl.h>
#include <drm_fourcc.h>
#include <gbm.h>
#include <poll.h>
#include <unistd.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <chrono>
#include <cstring>
#include <map>

namespace imp::drivers::egl {
namespace {

static_assert(kScanoutFormat == GBM_FORMAT_XRGB8888);
static_assert(kModifierInvalid == DRM_FORMAT_MOD_INVALID && kModifierLinear == DRM_FORMAT_MOD_LINEAR);
// kms_modifiers.cpp parses IN_FORMATS with these sizes spelled out.
static_assert(sizeof(drm_format_modifier_blob) == 24 && sizeof(drm_format_modifier) == 24);
static_assert(offsetof(drm_format_modifier_blob, modifiers_offset) == 20 && offsetof(drm_format_modifier, modifier) == 16);

std::string errnoText() { return std::strerror(errno); }

// Lives as the GBM buffer's user data: GBM destroys buffers with the surface, and the
// framebuffer made for one must go with it.
struct FramebufferRecord {
  int fd;
  std::uint32_t fb;
};

void destroyFramebufferRecord(gbm_bo*, void* data) {
  auto* record = static_cast<FramebufferRecord*>(data);
  drmModeRmFB(record->fd, record->fb);
  delete record;
}

// drmGetDevices2 as kmscube's find_drm_device calls it (flags 0, up to 64 devices).
Result<std::vector<KmsDeviceNode>> listDevices() {
  constexpr int kMaxDevices = 64;
  drmDevicePtr devices[kMaxDevices] = {};
  const int count = drmGetDevices2(0, devices, kMaxDevices);
  if (count < 0) return fail(ErrorCode::Io, std::string("drmGetDevices2: ") + std::strerror(-count));
  std::vector<KmsDeviceNode> out;
  for (int i = 0; i < count; ++i) {
    KmsDeviceNode node;
    if ((devices[i]->available_nodes & (1 << DRM_NODE_PRIMARY)) != 0) node.primary = devices[i]->nodes[DRM_NODE_PRIMARY];
    if ((devices[i]->available_nodes & (1 << DRM_NODE_RENDER)) != 0) node.render = devices[i]->nodes[DRM_NODE_RENDER];
    out.push_back(std::move(node));
  }
  drmFreeDevices(devices, count);
  return out;
}

// The plane's "type" and IN_FORMATS properties (kmscube's get_plane_id reads "type").
KmsPlane readPlane(int fd, std::uint32_t id, std::uint32_t possibleCrtcs) {
  KmsPlane plane{id, possibleCrtcs, false, {}};
  drmModeObjectProperties* props = drmModeObjectGetProperties(fd, id, DRM_MODE_OBJECT_PLANE);
  if (props == nullptr) return plane;
  for (std::uint32_t j = 0; j < props->count_props; ++j) {
    drmModePropertyRes* p = drmModeGetProperty(fd, props->props[j]);
    if (p == nullptr) continue;
    if (std::strcmp(p->name, "type") == 0) plane.primary = props->prop_values[j] == DRM_PLANE_TYPE_PRIMARY;
    if (std::strcmp(p->name, "IN_FORMATS") == 0) {
      drmModePropertyBlobRes* blob = drmModeGetPropertyBlob(fd, static_cast<std::uint32_t>(props->prop_values[j]));
      if (blob != nullptr) {
        const auto* bytes = static_cast<const std::uint8_t*>(blob->data);
        plane.inFormats.assign(bytes, bytes + blob->length);
        drmModeFreePropertyBlob(blob);
      }
    }
    drmModeFreeProperty(p);
  }
  drmModeFreeObjectProperties(props);
  return plane;
}

std::vector<KmsPlane> readPlanes(int fd) {
  std::vector<KmsPlane> out;
  drmModePlaneRes* planes = drmModeGetPlaneResources(fd);
  if (planes == nullptr) return out;  // then the plain path: no IN_FORMATS to read
  for (std::uint32_t i = 0; i < planes->count_planes; ++i) {
    drmModePlane* plane = drmModeGetPlane(fd, planes->planes[i]);
    if (plane == nullptr) continue;
    out.push_back(readPlane(fd, plane->plane_id, plane->possible_crtcs));
    drmModeFreePlane(plane);
  }
  drmModeFreePlaneResources(planes);
  return out;
}

class SystemKmsIo final : public KmsIo {
 public:
  ~SystemKmsIo() override { closeDevice(); }

  Result<std::vector<KmsDeviceNode>> devices() override { return listDevices(); }

  Status open(const std::string& devicePath) override {
    closeDevice();
    path_ = devicePath;
    fd_ = ::open(devicePath.c_str(), O_RDWR | O_CLOEXEC);
    if (fd_ < 0) {
      const ErrorCode code = errno == ENOENT || errno == ENODEV || errno == ENXIO ? ErrorCode::Disconnected : ErrorCode::Io;
      return fail(code, "cannot open " + devicePath + ": " + errnoText() + (errno == EACCES ? " (is the user in group video?)" : ""));
    }
    drmModeRes* res = drmModeGetResources(fd_);
    if (res == nullptr)
      return fail(ErrorCode::Unsupported, devicePath + " is not a KMS device (drmModeGetResources: " + errnoText() + ")");
    drmModeFreeResources(res);
    // Without it the kernel lists overlay planes only, and the primary plane's
    // IN_FORMATS stays out of reach (drm_mode_getplane_res, drm_plane.c).
    if (drmSetClientCap(fd_, DRM_CLIENT_CAP_UNIVERSAL_PLANES, 1) != 0) universalPlanes_ = false;
    return {};
  }

  Result<KmsResources> resources() override {
    drmModeRes* res = drmModeGetResources(fd_);
    if (res == nullptr) return fail(ErrorCode::Io, "drmModeGetResources on " + path_ + ": " + errnoText());
    KmsResources out;
    for (int i = 0; i < res->count_crtcs; ++i) out.crtcs.push_back(res->crtcs[i]);
    for (int i = 0; i < res->count_encoders; ++i) {
      drmModeEncoder* e = drmModeGetEncoder(fd_, res->encoders[i]);
      if (e == nullptr) continue;
      out.encoders.push_back({e->encoder_id, e->crtc_id, e->possible_crtcs});
      drmModeFreeEncoder(e);
    }
    for (int i = 0; i < res->count_connectors; ++i) {
      drmModeConnector* c = drmModeGetConnector(fd_, res->connectors[i]);
      if (c == nullptr) continue;
      KmsConnector k;
      k.id = c->connector_id;
      const char* type = drmModeGetConnectorTypeName(c->connector_type);
      k.name = std::string(type != nullptr ? type : "Unknown") + "-" + std::to_string(c->connector_type_id);
      k.connected = c->connection == DRM_MODE_CONNECTED;
      k.encoderId = c->encoder_id;
      for (int e = 0; e < c->count_encoders; ++e) k.encoders.push_back(c->encoders[e]);
      auto& modes = modes_[k.id];
      modes.assign(c->modes, c->modes + c->count_modes);
      for (int m = 0; m < c->count_modes; ++m)
        k.modes.push_back({c->modes[m].hdisplay, c->modes[m].vdisplay, static_cast<int>(c->modes[m].vrefresh),
                           (c->modes[m].type & DRM_MODE_TYPE_PREFERRED) != 0, m});
      out.connectors.push_back(std::move(k));
      drmModeFreeConnector(c);
    }
    drmModeFreeResources(res);
    if (universalPlanes_) out.planes = readPlanes(fd_);
    std::uint64_t cap = 0;
    out.addFb2Modifiers = drmGetCap(fd_, DRM_CAP_ADDFB2_MODIFIERS, &cap) == 0 && cap != 0;
    if (drmVersion* v = drmGetVersion(fd_); v != nullptr) {
      out.driver = v->name != nullptr ? v->name : "";
      drmFreeVersion(v);
    }
    return out;
  }

  Status createSurface(int width, int height, const std::vector<std::uint64_t>& modifiers) override {
    if (gbm_ == nullptr) gbm_ = gbm_create_device(fd_);
    if (gbm_ == nullptr) return fail(ErrorCode::Unsupported, "gbm_create_device on " + path_ + " failed");
    const auto w = static_cast<std::uint32_t>(width), h = static_cast<std::uint32_t>(height);
    // gbm.h: the modifier variant takes no usage flags; GBM implies scan-out and rendering.
    surface_ = modifiers.empty()
                   ? gbm_surface_create(gbm_, w, h, GBM_FORMAT_XRGB8888, GBM_BO_USE_SCANOUT | GBM_BO_USE_RENDERING)
                   : gbm_surface_create_with_modifiers(gbm_, w, h, GBM_FORMAT_XRGB8888, modifiers.data(),
                                                       static_cast<unsigned>(modifiers.size()));
    if (surface_ == nullptr) {
      const char* call = modifiers.empty() ? "gbm_surface_create " : "gbm_surface_create_with_modifiers ";
      return fail(ErrorCode::Unsupported, call + std::to_string(width) + "x" + std::to_string(height) + " XRGB8888 on " +
                                              path_ + ": " + errnoText());
    }
    return {};
  }
  void* gbmDevice() override { return gbm_; }
  void* gbmSurface() override { return surface_; }

  KmsBuffer lockFrontBuffer() override { return gbm_surface_lock_front_buffer(surface_); }
  void releaseBuffer(KmsBuffer buffer) override { gbm_surface_release_buffer(surface_, static_cast<gbm_bo*>(buffer)); }
  std::uint32_t cachedFramebuffer(KmsBuffer buffer) override {
    auto* record = static_cast<FramebufferRecord*>(gbm_bo_get_user_data(static_cast<gbm_bo*>(buffer)));
    return record != nullptr ? record->fb : 0;
  }
  void cacheFramebuffer(KmsBuffer buffer, std::uint32_t framebuffer) override {
    gbm_bo_set_user_data(static_cast<gbm_bo*>(buffer), new FramebufferRecord{fd_, framebuffer}, &destroyFramebufferRecord);
  }
  KmsBufferLayout bufferLayout(KmsBuffer buffer) override {
    auto* bo = static_cast<gbm_bo*>(buffer);
    KmsBufferLayout layout;
    layout.width = gbm_bo_get_width(bo);
    layout.height = gbm_bo_get_height(bo);
    layout.format = gbm_bo_get_format(bo);
    layout.modifier = gbm_bo_get_modifier(bo);
    layout.planes = std::clamp(gbm_bo_get_plane_count(bo), 1, 4);
    for (int i = 0; i < layout.planes; ++i) {
      const auto p = static_cast<std::size_t>(i);
      layout.handles[p] = gbm_bo_get_handle_for_plane(bo, i).u32;
      layout.strides[p] = gbm_bo_get_stride_for_plane(bo, i);
      layout.offsets[p] = gbm_bo_get_offset(bo, i);
    }
    return layout;
  }
  Result<std::uint32_t> addFramebuffer(const KmsBufferLayout& l, bool withModifiers) override {
    std::uint32_t fb = 0;
    if (withModifiers) {
      std::uint64_t modifiers[4] = {};
      for (int i = 0; i < l.planes; ++i) modifiers[i] = l.modifier;  // one modifier for every plane (drm_mode.h)
      if (drmModeAddFB2WithModifiers(fd_, l.width, l.height, l.format, l.handles.data(), l.strides.data(), l.offsets.data(),
                                     modifiers, &fb, DRM_MODE_FB_MODIFIERS) != 0)
        return fail(ErrorCode::Io, "drmModeAddFB2WithModifiers on " + path_ + ": " + errnoText());
      return fb;
    }
    // As kmscube's fallback: plane 0 only, no modifier - the kernel infers the layout.
    const std::uint32_t handles[4] = {l.handles[0], 0, 0, 0};
    const std::uint32_t pitches[4] = {l.strides[0], 0, 0, 0};
    const std::uint32_t offsets[4] = {0, 0, 0, 0};
    if (drmModeAddFB2(fd_, l.width, l.height, l.format, handles, pitches, offsets, &fb, 0) != 0)
      return fail(ErrorCode::Io, "drmModeAddFB2 on " + path_ + ": " + errnoText());
    return fb;
  }

  Status saveCrtc(std::uint32_t crtcId) override {
    if (saved_ != nullptr) drmModeFreeCrtc(saved_);
    saved_ = drmModeGetCrtc(fd_, crtcId);
    if (saved_ == nullptr) return fail(ErrorCode::Io, "drmModeGetCrtc " + std::to_string(crtcId) + " on " + path_ + ": " + errnoText());
    return {};
  }
  Status setCrtc(std::uint32_t crtcId, std::uint32_t framebuffer, std::uint32_t connectorId, const KmsMode& mode) override {
    auto it = modes_.find(connectorId);
    if (it == modes_.end() || mode.index < 0 || static_cast<std::size_t>(mode.index) >= it->second.size())
      return fail(ErrorCode::Internal, "mode " + std::to_string(mode.index) + " of connector " + std::to_string(connectorId) + " is unknown");
    connectorId_ = connectorId;
    std::uint32_t connector = connectorId;
    if (drmModeSetCrtc(fd_, crtcId, framebuffer, 0, 0, &connector, 1, &it->second[static_cast<std::size_t>(mode.index)]) != 0)
      return fail(ErrorCode::Io, "drmModeSetCrtc on " + path_ + ": " + errnoText() +
                                     (errno == EACCES || errno == EPERM ? " (another display server holds DRM master?)" : ""));
    return {};
  }
  Status pageFlip(std::uint32_t crtcId, std::uint32_t framebuffer, bool async) override {
    flipDone_ = false;
    const std::uint32_t flags = DRM_MODE_PAGE_FLIP_EVENT | (async ? DRM_MODE_PAGE_FLIP_ASYNC : 0u);
    if (drmModePageFlip(fd_, crtcId, framebuffer, flags, this) != 0)
      return fail(ErrorCode::Io, std::string("drmModePageFlip") + (async ? " (async)" : "") + " on " + path_ + ": " + errnoText());
    return {};
  }
  Result<bool> waitForFlip(int timeoutMs) override {
    drmEventContext events{};
    events.version = 2;  // page_flip_handler, without the crtc id of version 3
    events.page_flip_handler = [](int, unsigned, unsigned, unsigned, void* self) {
      static_cast<SystemKmsIo*>(self)->flipDone_ = true;
    };
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
    while (!flipDone_) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd p{fd_, POLLIN, 0};
      const int ready = ::poll(&p, 1, static_cast<int>(left.count()));
      if (ready < 0 && errno == EINTR) continue;
      if (ready < 0) return fail(ErrorCode::Io, "poll on " + path_ + ": " + errnoText());
      if (ready == 0) return false;
      if (drmHandleEvent(fd_, &events) != 0) return fail(ErrorCode::Io, "drmHandleEvent on " + path_ + ": " + errnoText());
    }
    return true;
  }
  void restoreCrtc() override {
    if (saved_ == nullptr) return;
    std::uint32_t connector = connectorId_;
    if (saved_->mode_valid)
      drmModeSetCrtc(fd_, saved_->crtc_id, saved_->buffer_id, saved_->x, saved_->y, &connector, 1, &saved_->mode);
    else
      drmModeSetCrtc(fd_, saved_->crtc_id, 0, 0, 0, nullptr, 0, nullptr);  // it was off
  }

 private:
  void closeDevice() {
    if (saved_ != nullptr) drmModeFreeCrtc(saved_);
    if (surface_ != nullptr) gbm_surface_destroy(surface_);
    if (gbm_ != nullptr) gbm_device_destroy(gbm_);
    if (fd_ >= 0) ::close(fd_);
    saved_ = nullptr;
    surface_ = nullptr;
    gbm_ = nullptr;
    fd_ = -1;
    universalPlanes_ = true;
    modes_.clear();
  }

  std::string path_;
  bool universalPlanes_ = true;
  int fd_ = -1;
  gbm_device* gbm_ = nullptr;
  gbm_surface* surface_ = nullptr;
  drmModeCrtc* saved_ = nullptr;
  std::uint32_t connectorId_ = 0;
  std::map<std::uint32_t, std::vector<drmModeModeInfo>> modes_;  // KmsMode::index points in here
  bool flipDone_ = false;
};

}  // namespace

std::unique_ptr<KmsIo> systemKmsIo() { return std::make_unique<SystemKmsIo>(); }

}  // namespace imp::drivers::egl
