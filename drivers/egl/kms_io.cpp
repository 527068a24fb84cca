// The real KmsIo: the only code that calls libdrm and libgbm.
#include "drivers/egl/kms_io.hpp"

#include <fcntl.h>
#include <gbm.h>
#include <poll.h>
#include <unistd.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>

namespace imp::drivers::egl {
namespace {

static_assert(kScanoutFormat == GBM_FORMAT_XRGB8888);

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

class SystemKmsIo final : public KmsIo {
 public:
  ~SystemKmsIo() override {
    if (saved_ != nullptr) drmModeFreeCrtc(saved_);
    if (surface_ != nullptr) gbm_surface_destroy(surface_);
    if (gbm_ != nullptr) gbm_device_destroy(gbm_);
    if (fd_ >= 0) ::close(fd_);
  }

  Status open(const std::string& devicePath) override {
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
    return out;
  }

  Status createSurface(int width, int height) override {
    gbm_ = gbm_create_device(fd_);
    if (gbm_ == nullptr) return fail(ErrorCode::Unsupported, "gbm_create_device on " + path_ + " failed");
    surface_ = gbm_surface_create(gbm_, static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height),
                                  GBM_FORMAT_XRGB8888, GBM_BO_USE_SCANOUT | GBM_BO_USE_RENDERING);
    if (surface_ == nullptr)
      return fail(ErrorCode::Unsupported, "gbm_surface_create " + std::to_string(width) + "x" + std::to_string(height) +
                                              " XRGB8888 on " + path_ + ": " + errnoText());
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
  Result<std::uint32_t> addFramebuffer(KmsBuffer buffer) override {
    auto* bo = static_cast<gbm_bo*>(buffer);
    const std::uint32_t handles[4] = {gbm_bo_get_handle(bo).u32, 0, 0, 0};
    const std::uint32_t pitches[4] = {gbm_bo_get_stride(bo), 0, 0, 0};
    const std::uint32_t offsets[4] = {0, 0, 0, 0};
    std::uint32_t fb = 0;
    if (drmModeAddFB2(fd_, gbm_bo_get_width(bo), gbm_bo_get_height(bo), gbm_bo_get_format(bo), handles, pitches, offsets,
                      &fb, 0) != 0)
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
  std::string path_;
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
