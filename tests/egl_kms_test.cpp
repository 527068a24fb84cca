// The egl-kms display against a fake KmsIo: which card, connector, mode and CRTC it
// picks, which buffer layout (modifiers or the plain path) and its fallbacks, the
// buffer sequence of each frame (SetCrtc first, then PageFlip; a buffer released only
// after the next flip; one framebuffer per GBM buffer) and its config errors - no GPU
// and no /dev/dri needed. What the fake does is what the cited source says a real
// driver does; nothing here has run against a GPU.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <set>

#include "drivers/egl/kms_device.hpp"
#include "drivers/egl/kms_modifiers.hpp"
#include "drivers/egl/kms_scanout.hpp"
#include "drivers/egl/kms_select.hpp"
#include "drivers/egl/register_egl.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp {
namespace {

using drivers::egl::KmsBuffer;
using drivers::egl::KmsBufferLayout;
using drivers::egl::KmsConnector;
using drivers::egl::KmsDeviceNode;
using drivers::egl::KmsMode;
using drivers::egl::KmsPlane;
using drivers::egl::KmsResources;

// drm_fourcc.h: XRGB8888, ARGB8888, NV12 and Intel's X- and Y-tiled modifiers.
constexpr std::uint32_t kXrgb = 0x34325258, kArgb = 0x34325241, kNv12 = 0x3231564e;
constexpr std::uint64_t kLinear = 0, kXTiled = 0x0100000000000001ULL, kYTiled = 0x0100000000000002ULL;

struct BlobModifier {
  std::uint64_t formats;  // bit i: formats[offset + i]
  std::uint32_t offset;
  std::uint64_t modifier;
};

// An IN_FORMATS blob laid out as drm_mode.h's struct drm_format_modifier_blob says
// (header, __u32 formats[], struct drm_format_modifier[]), and as the kernel's
// create_in_format_blob (drm_plane.c) fills it: formats right after the header, then
// the modifiers, 8-byte aligned.
std::vector<std::uint8_t> inFormatsBlob(const std::vector<std::uint32_t>& formats, const std::vector<BlobModifier>& modifiers) {
  const std::uint32_t formatsOffset = 24;
  const std::uint32_t modifiersOffset = (formatsOffset + 4 * static_cast<std::uint32_t>(formats.size()) + 7) & ~7u;
  std::vector<std::uint8_t> blob(modifiersOffset + 24 * modifiers.size());
  auto put = [&](std::size_t at, auto value) { std::memcpy(blob.data() + at, &value, sizeof value); };
  put(0, std::uint32_t{1});  // FORMAT_BLOB_CURRENT
  put(8, static_cast<std::uint32_t>(formats.size()));
  put(12, formatsOffset);
  put(16, static_cast<std::uint32_t>(modifiers.size()));
  put(20, modifiersOffset);
  for (std::size_t i = 0; i < formats.size(); ++i) put(formatsOffset + 4 * i, formats[i]);
  for (std::size_t i = 0; i < modifiers.size(); ++i) {
    put(modifiersOffset + 24 * i, modifiers[i].formats);
    put(modifiersOffset + 24 * i + 8, modifiers[i].offset);
    put(modifiersOffset + 24 * i + 16, modifiers[i].modifier);
  }
  return blob;
}

// A plane of each kind for each CRTC, as drivers with universal planes list them
// (drmModeGetPlaneResources after DRM_CLIENT_CAP_UNIVERSAL_PLANES): the overlay first,
// so "the first plane that fits" would be the wrong one (kmscube's get_plane_id keeps
// looking until it finds "type" == DRM_PLANE_TYPE_PRIMARY).
void addPlanes(KmsResources& r) {
  r.addFb2Modifiers = true;
  r.planes.push_back({30, 0b11, false, inFormatsBlob({kXrgb}, {{0b1, 0, kLinear}})});
  r.planes.push_back({31, 0b01, true,
                      inFormatsBlob({kNv12, kXrgb, kArgb}, {{0b111, 0, kLinear}, {0b110, 0, kXTiled}, {0b100, 0, kYTiled}})});
  r.planes.push_back({32, 0b10, true, inFormatsBlob({kXrgb}, {{0b1, 0, kYTiled}})});
}

// Three connectors: DP-1 unplugged, HDMI-A-1 plugged in and idle, HDMI-A-2 plugged in
// and driven by CRTC 42 already.
KmsResources station() {
  KmsResources r;
  r.crtcs = {41, 42};
  r.encoders = {{20, 0, 0b11}, {21, 42, 0b10}};
  r.connectors.push_back({5, "DP-1", false, 0, {20}, {}});
  r.connectors.push_back({7, "HDMI-A-1", true, 0, {20},
                          {{1920, 1080, 60, true, 0}, {1280, 720, 60, false, 1}, {800, 600, 75, false, 2},
                           {800, 600, 60, false, 3}}});
  r.connectors.push_back({8, "HDMI-A-2", true, 21, {21}, {{1024, 768, 60, true, 0}}});
  return r;
}

// Records every call, in order, as one line each.
class FakeKms final : public drivers::egl::KmsIo {
 public:
  std::set<std::string> openable = {"/dev/dri/card0"};
  // What drmGetDevices2 lists; a device absent from `openable` fails to open.
  std::vector<KmsDeviceNode> nodes = {{"/dev/dri/card0", "/dev/dri/renderD128"}};
  KmsResources res = station();
  std::map<std::string, KmsResources> perDevice;  // else `res`
  bool gbm = false;              // false: every surface fails, and opening stops there
  bool refuseModifiers = false;  // gbm_surface_create_with_modifiers returns NULL
  bool refuseFbModifiers = false;
  std::uint64_t bufferModifier = drivers::egl::kModifierInvalid;  // gbm_bo_get_modifier
  bool flipCompletes = true;
  bool asyncFlips = true;
  std::vector<std::string> log;
  std::set<int> locked;

  Result<std::vector<KmsDeviceNode>> devices() override { return nodes; }
  Status open(const std::string& path) override {
    log.push_back("open " + path);
    if (openable.count(path) == 0) return fail(ErrorCode::Disconnected, "cannot open " + path + ": No such file or directory");
    current_ = path;
    return {};
  }
  Result<KmsResources> resources() override {
    auto it = perDevice.find(current_);
    return it != perDevice.end() ? it->second : res;
  }
  Status createSurface(int w, int h, const std::vector<std::uint64_t>& modifiers) override {
    std::string line = "createSurface " + std::to_string(w) + "x" + std::to_string(h);
    for (std::uint64_t m : modifiers) line.append(" ").append(drivers::egl::modifierName(m));
    log.push_back(line);
    // Mesa's gbm_dri.c (gbm_dri_bo_create / surface): "Modifiers specified, but DRI is
    // too old", errno ENOSYS, NULL; kmscube's init_gbm (common.c) then makes a plain one.
    if (!modifiers.empty() && refuseModifiers)
      return fail(ErrorCode::Unsupported, "gbm_surface_create_with_modifiers: Function not implemented");
    if (!gbm) return fail(ErrorCode::Unsupported, "the fake has no GBM");
    return {};
  }
  void* gbmDevice() override { return nullptr; }
  void* gbmSurface() override { return nullptr; }
  // Like a GBM surface of three buffers: the next one not locked, none when all are.
  KmsBuffer lockFrontBuffer() override {
    for (int i = 0; i < 3; ++i) {
      const int bo = (next_ + i) % 3;
      if (locked.count(bo) != 0) continue;
      locked.insert(bo);
      next_ = bo + 1;
      log.push_back("lock bo" + std::to_string(bo));
      return &buffers_[bo];
    }
    return nullptr;
  }
  void releaseBuffer(KmsBuffer b) override {
    locked.erase(index(b));
    log.push_back("release bo" + std::to_string(index(b)));
  }
  std::uint32_t cachedFramebuffer(KmsBuffer b) override {
    auto it = userData_.find(index(b));
    return it == userData_.end() ? 0 : it->second;
  }
  void cacheFramebuffer(KmsBuffer b, std::uint32_t fb) override { userData_[index(b)] = fb; }
  KmsBufferLayout bufferLayout(KmsBuffer b) override {
    KmsBufferLayout l{800, 600, kXrgb, 1, {static_cast<std::uint32_t>(index(b) + 1)}, {3200}, {0}, bufferModifier};
    return l;
  }
  Result<std::uint32_t> addFramebuffer(const KmsBufferLayout& l, bool withModifiers) override {
    const std::uint32_t fb = 100 + l.handles[0] - 1;
    if (withModifiers) {
      log.push_back("addFB2WithModifiers fb" + std::to_string(fb) + " " + drivers::egl::modifierName(l.modifier));
      // The call can be refused (the kernel answers EINVAL where the driver takes no
      // framebuffer modifiers); kmscube's drm_fb_get_from_bo (drm-common.c) prints
      // "Modifiers failed!" and makes the framebuffer with drmModeAddFB2.
      if (refuseFbModifiers) return fail(ErrorCode::Io, "drmModeAddFB2WithModifiers: Invalid argument");
      return fb;
    }
    log.push_back("addFB fb" + std::to_string(fb));
    return fb;
  }
  Status saveCrtc(std::uint32_t crtc) override {
    log.push_back("saveCrtc " + std::to_string(crtc));
    return {};
  }
  Status setCrtc(std::uint32_t crtc, std::uint32_t fb, std::uint32_t connector, const KmsMode& mode) override {
    log.push_back("setCrtc " + std::to_string(crtc) + " fb" + std::to_string(fb) + " connector " + std::to_string(connector) +
                  " " + drivers::egl::modeName(mode));
    return {};
  }
  Status pageFlip(std::uint32_t crtc, std::uint32_t fb, bool async) override {
    log.push_back(std::string(async ? "asyncFlip " : "flip ") + std::to_string(crtc) + " fb" + std::to_string(fb));
    if (async && !asyncFlips) return fail(ErrorCode::Io, "drmModePageFlip (async): Invalid argument");
    return {};
  }
  Result<bool> waitForFlip(int) override {
    log.push_back(flipCompletes ? "flipped" : "no flip event");
    return flipCompletes;
  }
  void restoreCrtc() override { log.push_back("restoreCrtc"); }

 private:
  int index(KmsBuffer b) const { return static_cast<int>(static_cast<const char*>(b) - buffers_); }
  char buffers_[3] = {};
  int next_ = 0;
  std::string current_;
  std::map<int, std::uint32_t> userData_;
};

ParamNode displayNode(const std::string& body) {
  static ParamNode root;
  root = *config::parseYaml("devices:\n  display:\n" + body, "rig.yaml");
  return **root.atPath({"devices", "display"});
}

bool mentions(const Error& e, const std::string& text) { return e.message.find(text) != std::string::npos; }

TEST(KmsSelect, AutoTakesTheFirstConnectedConnector) {
  auto c = drivers::egl::selectConnector(station(), "auto", "/dev/dri/card0", displayNode("    backend: egl-kms\n"));
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->name, "HDMI-A-1");
}

TEST(KmsSelect, ConnectorsByName) {
  const ParamNode p = displayNode("    backend: egl-kms\n    connector: HDMI-A-2\n");
  auto byName = drivers::egl::selectConnector(station(), "HDMI-A-2", "/dev/dri/card0", p);
  ASSERT_TRUE(byName) << byName.error().message;
  EXPECT_EQ(byName->id, 8u);

  auto unplugged = drivers::egl::selectConnector(station(), "DP-1", "/dev/dri/card0", p);
  ASSERT_FALSE(unplugged);
  EXPECT_EQ(unplugged.error().code, ErrorCode::Disconnected);
  EXPECT_TRUE(mentions(unplugged.error(), "devices.display.connector")) << unplugged.error().message;
  EXPECT_TRUE(mentions(unplugged.error(), "'DP-1' on /dev/dri/card0 is not connected")) << unplugged.error().message;

  auto unknown = drivers::egl::selectConnector(station(), "VGA-1", "/dev/dri/card0", p);
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().code, ErrorCode::NotFound);
  EXPECT_TRUE(mentions(unknown.error(), "rig.yaml:4: devices.display.connector: no connector 'VGA-1'")) << unknown.error().message;
  EXPECT_TRUE(mentions(unknown.error(), "HDMI-A-1 (connected)")) << unknown.error().message;
}

TEST(KmsSelect, NothingConnectedIsDisconnected) {
  KmsResources r = station();
  for (auto& c : r.connectors) c.connected = false;
  auto c = drivers::egl::selectConnector(r, "auto", "/dev/dri/card1", displayNode("    backend: egl-kms\n"));
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().code, ErrorCode::Disconnected);
  // The key is not in the file: the error names it after the device node.
  EXPECT_TRUE(mentions(c.error(), "devices.display: connector: no connected output on /dev/dri/card1")) << c.error().message;
}

TEST(KmsSelect, Modes) {
  const KmsConnector hdmi = station().connectors[1];
  const ParamNode p = displayNode("    backend: egl-kms\n    mode: x\n");
  auto preferred = drivers::egl::selectMode(hdmi, "preferred", p);
  ASSERT_TRUE(preferred);
  EXPECT_EQ(drivers::egl::modeName(*preferred), "1920x1080@60");
  auto bySize = drivers::egl::selectMode(hdmi, "800x600", p);
  ASSERT_TRUE(bySize);
  EXPECT_EQ(bySize->refreshHz, 75);  // of that size, the highest refresh
  auto exact = drivers::egl::selectMode(hdmi, "800x600@60", p);
  ASSERT_TRUE(exact);
  EXPECT_EQ(exact->index, 3);

  auto absent = drivers::egl::selectMode(hdmi, "640x480", p);
  ASSERT_FALSE(absent);
  EXPECT_EQ(absent.error().code, ErrorCode::NotFound);
  EXPECT_TRUE(mentions(absent.error(), "devices.display.mode: 'HDMI-A-1' has no mode 640x480")) << absent.error().message;
  EXPECT_TRUE(mentions(absent.error(), "800x600@75")) << absent.error().message;
  for (const char* bad : {"wide", "800x", "800x600@", "0x600", "800x600@60Hz"}) {
    auto malformed = drivers::egl::selectMode(hdmi, bad, p);
    ASSERT_FALSE(malformed) << bad;
    EXPECT_EQ(malformed.error().code, ErrorCode::InvalidArgument) << bad;
    EXPECT_TRUE(mentions(malformed.error(), "devices.display.mode")) << malformed.error().message;
  }
}

TEST(KmsSelect, CrtcKeepsTheCurrentOneElseAFreeOne) {
  const KmsResources r = station();
  EXPECT_EQ(drivers::egl::selectCrtc(r, r.connectors[2]).value(), 42u);  // drives HDMI-A-2 already
  EXPECT_EQ(drivers::egl::selectCrtc(r, r.connectors[1]).value(), 41u);  // 42 is taken
  KmsResources busy = r;
  busy.encoders[0].possibleCrtcs = 0b10;
  EXPECT_FALSE(drivers::egl::selectCrtc(busy, busy.connectors[1]));
}

using Log = std::vector<std::string>;

TEST(KmsScanout, SetsTheCrtcFirstThenFlipsAndReleasesAfterTheNextFlip) {
  FakeKms io;
  drivers::egl::KmsScanout scanout(io, {41, 7, {800, 600, 60, false, 3}}, true);
  for (int frame = 0; frame < 4; ++frame) {
    ASSERT_TRUE(scanout.finishPendingFlip());
    auto s = scanout.showFrontBuffer();
    ASSERT_TRUE(s) << s.error().message;
  }
  EXPECT_EQ(io.log, (Log{"lock bo0", "addFB fb100", "setCrtc 41 fb100 connector 7 800x600@60",  //
                         "lock bo1", "addFB fb101", "flip 41 fb101", "flipped", "release bo0",  //
                         "lock bo2", "addFB fb102", "flip 41 fb102", "flipped", "release bo1",  //
                         "lock bo0", "flip 41 fb100", "flipped", "release bo2"}));  // fb100 cached on bo0
  EXPECT_EQ(io.locked, (std::set<int>{0}));  // only the one on screen

  io.log.clear();
  scanout.stop();
  EXPECT_EQ(io.log, (Log{"restoreCrtc", "release bo0"}));
  EXPECT_TRUE(io.locked.empty());
  ASSERT_TRUE(scanout.showFrontBuffer());  // started again: a modeset again
  EXPECT_EQ(io.log.back(), "setCrtc 41 fb101 connector 7 800x600@60");
}

TEST(KmsScanout, AFlipThatTimesOutKeepsItsBuffersUntilItCompletes) {
  FakeKms io;
  drivers::egl::KmsScanout scanout(io, {41, 7, {800, 600, 60, false, 3}}, true, 5);
  ASSERT_TRUE(scanout.showFrontBuffer());
  io.flipCompletes = false;
  auto s = scanout.showFrontBuffer();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, ErrorCode::Timeout);
  EXPECT_TRUE(mentions(s.error(), "5 ms")) << s.error().message;
  EXPECT_EQ(io.locked, (std::set<int>{0, 1}));  // bo0 may still be on screen
  EXPECT_FALSE(scanout.finishPendingFlip());     // the next frame waits again, and drops
  EXPECT_FALSE(scanout.showFrontBuffer());       // no second flip on top of a pending one
  io.flipCompletes = true;
  ASSERT_TRUE(scanout.finishPendingFlip());
  EXPECT_EQ(io.log.back(), "release bo0");
  EXPECT_EQ(io.locked, (std::set<int>{1}));
}

TEST(KmsScanout, WithoutVsyncFlipsAsyncAndFallsBackWhereTheDriverCannot) {
  FakeKms io;
  io.asyncFlips = false;
  drivers::egl::KmsScanout scanout(io, {41, 7, {800, 600, 60, false, 3}}, false);
  for (int frame = 0; frame < 3; ++frame) ASSERT_TRUE(scanout.showFrontBuffer());
  EXPECT_FALSE(scanout.asyncFlipsWork());
  EXPECT_EQ(io.log, (Log{"lock bo0", "addFB fb100", "setCrtc 41 fb100 connector 7 800x600@60",                       //
                         "lock bo1", "addFB fb101", "asyncFlip 41 fb101", "flip 41 fb101", "flipped", "release bo0",  //
                         "lock bo2", "addFB fb102", "flip 41 fb102", "flipped", "release bo1"}));
}

// The display owns its KmsIo; this one hands every call to a fake the test keeps.
class ForwardKms final : public drivers::egl::KmsIo {
 public:
  explicit ForwardKms(FakeKms& fake) : f_(fake) {}
  Result<std::vector<KmsDeviceNode>> devices() override { return f_.devices(); }
  Status open(const std::string& p) override { return f_.open(p); }
  Result<KmsResources> resources() override { return f_.resources(); }
  Status createSurface(int w, int h, const std::vector<std::uint64_t>& m) override { return f_.createSurface(w, h, m); }
  void* gbmDevice() override { return nullptr; }
  void* gbmSurface() override { return nullptr; }
  KmsBuffer lockFrontBuffer() override { return f_.lockFrontBuffer(); }
  void releaseBuffer(KmsBuffer b) override { f_.releaseBuffer(b); }
  std::uint32_t cachedFramebuffer(KmsBuffer b) override { return f_.cachedFramebuffer(b); }
  void cacheFramebuffer(KmsBuffer b, std::uint32_t fb) override { f_.cacheFramebuffer(b, fb); }
  KmsBufferLayout bufferLayout(KmsBuffer b) override { return f_.bufferLayout(b); }
  Result<std::uint32_t> addFramebuffer(const KmsBufferLayout& l, bool m) override { return f_.addFramebuffer(l, m); }
  Status saveCrtc(std::uint32_t c) override { return f_.saveCrtc(c); }
  Status setCrtc(std::uint32_t c, std::uint32_t fb, std::uint32_t k, const KmsMode& m) override { return f_.setCrtc(c, fb, k, m); }
  Status pageFlip(std::uint32_t c, std::uint32_t fb, bool a) override { return f_.pageFlip(c, fb, a); }
  Result<bool> waitForFlip(int t) override { return f_.waitForFlip(t); }
  void restoreCrtc() override { f_.restoreCrtc(); }

 private:
  FakeKms& f_;
};

// Through the registry, as a rig config opens it.
Result<std::unique_ptr<Display>> openKms(FakeKms& fake, const std::string& body) {
  DeviceRegistry registry;
  drivers::registerEglDisplays(registry, [&fake] { return std::make_unique<ForwardKms>(fake); });
  const ParamNode node = displayNode("    backend: egl-kms\n" + body);
  static RigContext context;
  return registry.create<Display>({"display", node, context});
}

TEST(KmsDisplay, AMissingDeviceIsDisconnectedAndNamesIt) {
  FakeKms fake;
  auto d = openKms(fake, "    device: /dev/dri/card9\n");
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().code, ErrorCode::Disconnected);
  EXPECT_TRUE(mentions(d.error(), "devices.display.device: cannot open /dev/dri/card9")) << d.error().message;
}

TEST(KmsDisplay, ConfigErrorsNameTheKey) {
  FakeKms fake;
  auto typo = openKms(fake, "    conector: HDMI-A-1\n");
  ASSERT_FALSE(typo);
  EXPECT_TRUE(mentions(typo.error(), "unknown key 'conector'")) << typo.error().message;
  auto vsync = openKms(fake, "    vsync: sometimes\n");
  ASSERT_FALSE(vsync);
  EXPECT_TRUE(mentions(vsync.error(), "devices.display.vsync")) << vsync.error().message;
  auto connector = openKms(fake, "    connector: HDMI-A-3\n");
  ASSERT_FALSE(connector);
  // With device auto no card has HDMI-A-3 connected: the error is the device's.
  EXPECT_EQ(connector.error().code, ErrorCode::Disconnected);
  EXPECT_TRUE(mentions(connector.error(), "display (egl-kms): rig.yaml:3: devices.display: device: auto: no DRM card has "
                                          "'HDMI-A-3' connected")) << connector.error().message;
  auto named = openKms(fake, "    device: /dev/dri/card0\n    connector: HDMI-A-3\n");
  ASSERT_FALSE(named);
  EXPECT_EQ(named.error().code, ErrorCode::NotFound);
  EXPECT_TRUE(mentions(named.error(), "display (egl-kms): rig.yaml:5: devices.display.connector")) << named.error().message;
  auto mode = openKms(fake, "    mode: 1080p\n");
  ASSERT_FALSE(mode);
  EXPECT_TRUE(mentions(mode.error(), "devices.display.mode")) << mode.error().message;
  auto empty = openKms(fake, "    device: ''\n");
  ASSERT_FALSE(empty);
  EXPECT_TRUE(mentions(empty.error(), "devices.display.device: must be 'auto'")) << empty.error().message;
}

TEST(KmsDisplay, OpensTheChosenOutputUpToTheGbmSurface) {
  // The fake stops at GBM; what it was asked until then is the selection at work.
  FakeKms fake;
  auto d = openKms(fake, "    connector: HDMI-A-1\n    mode: 800x600@60\n");
  ASSERT_FALSE(d);
  EXPECT_TRUE(mentions(d.error(), "the fake has no GBM")) << d.error().message;
  EXPECT_EQ(fake.log, (Log{"open /dev/dri/card0", "saveCrtc 41", "createSurface 800x600"}));
}

// drmGetDevices2 lists card0 first; on a PC with a GPU, simpledrm (the firmware's boot
// framebuffer, drivers/gpu/drm/tiny/simpledrm.c) can be card0 with one "Unknown-1"
// connector and nothing the HMD is plugged into.
void simpledrmFirst(FakeKms& fake) {
  fake.nodes = {{"/dev/dri/card0", ""}, {"", "/dev/dri/renderD128"}, {"/dev/dri/card1", "/dev/dri/renderD129"}};
  fake.openable = {"/dev/dri/card0", "/dev/dri/card1"};
  KmsResources boot;
  boot.driver = "simpledrm";
  boot.crtcs = {33};
  boot.connectors.push_back({34, "Unknown-1", false, 0, {}, {}});
  fake.perDevice["/dev/dri/card0"] = boot;
  KmsResources gpu = station();
  gpu.driver = "amdgpu";
  addPlanes(gpu);
  fake.perDevice["/dev/dri/card1"] = gpu;
}

TEST(KmsDevice, AutoTakesTheFirstCardWithTheOutputConnected) {
  FakeKms fake;
  simpledrmFirst(fake);
  auto opened = drivers::egl::openKmsDevice(fake, "auto", "auto");
  ASSERT_TRUE(opened) << opened.error().message;
  EXPECT_EQ(opened->path, "/dev/dri/card1");
  EXPECT_EQ(opened->resources.driver, "amdgpu");
  // The render-only device is not opened: it cannot modeset (kmscube's find_drm_device
  // skips devices without 1 << DRM_NODE_PRIMARY in available_nodes).
  EXPECT_EQ(fake.log, (Log{"open /dev/dri/card0", "open /dev/dri/card1"}));

  fake.log.clear();
  auto named = drivers::egl::openKmsDevice(fake, "auto", "HDMI-A-2");
  ASSERT_TRUE(named) << named.error().message;
  EXPECT_EQ(named->path, "/dev/dri/card1");

  fake.log.clear();
  auto explicitPath = drivers::egl::openKmsDevice(fake, "/dev/dri/card0", "auto");
  ASSERT_TRUE(explicitPath) << explicitPath.error().message;  // as asked, even with nothing connected
  EXPECT_EQ(explicitPath->resources.driver, "simpledrm");
  EXPECT_EQ(fake.log, (Log{"open /dev/dri/card0"}));
}

TEST(KmsDevice, AutoWithNothingConnectedSaysWhatEachCardHad) {
  FakeKms fake;
  simpledrmFirst(fake);
  fake.openable.erase("/dev/dri/card1");
  auto opened = drivers::egl::openKmsDevice(fake, "auto", "auto");
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().code, ErrorCode::Disconnected);
  EXPECT_TRUE(mentions(opened.error(), "/dev/dri/card0 (simpledrm): nothing connected")) << opened.error().message;
  EXPECT_TRUE(mentions(opened.error(), "cannot open /dev/dri/card1")) << opened.error().message;

  fake.nodes = {{"", "/dev/dri/renderD128"}};
  auto none = drivers::egl::openKmsDevice(fake, "auto", "auto");
  ASSERT_FALSE(none);
  EXPECT_TRUE(mentions(none.error(), "no DRM card with a primary node")) << none.error().message;
}

TEST(KmsDisplay, AutoDeviceOpensTheGpuNotSimpledrmAndAsksForItsModifiers) {
  FakeKms fake;
  simpledrmFirst(fake);
  auto d = openKms(fake, "    mode: 800x600@60\n");
  ASSERT_FALSE(d);  // the fake stops at GBM
  EXPECT_TRUE(mentions(d.error(), "the fake has no GBM")) << d.error().message;
  // HDMI-A-1 on CRTC 41 (index 0): primary plane 31's modifiers for XRGB8888. The
  // refused modifier surface falls back to a plain one before the fake gives up.
  EXPECT_EQ(fake.log, (Log{"open /dev/dri/card0", "open /dev/dri/card1", "saveCrtc 41",
                           "createSurface 800x600 0x0000000000000000 0x0100000000000001", "createSurface 800x600"}));
}

TEST(KmsModifiers, ReadsInFormatsAsDrmModeHLaysItOut) {
  const auto blob = inFormatsBlob({kNv12, kXrgb, kArgb}, {{0b111, 0, kLinear}, {0b110, 0, kXTiled}, {0b100, 0, kYTiled}});
  EXPECT_EQ(drivers::egl::inFormatModifiers(blob, kXrgb).value(), (std::vector<std::uint64_t>{kLinear, kXTiled}));
  EXPECT_EQ(drivers::egl::inFormatModifiers(blob, kArgb).value(), (std::vector<std::uint64_t>{kLinear, kXTiled, kYTiled}));
  EXPECT_TRUE(drivers::egl::inFormatModifiers(blob, 0x20203852).value().empty());  // R8: not listed

  // drm_mode.h: `offset` slides the 64-bit window - format 64 is bit 0 of offset 64.
  std::vector<std::uint32_t> many(65, kNv12);
  many[64] = kXrgb;
  const auto wide = inFormatsBlob(many, {{0b1, 0, kXTiled}, {0b1, 64, kYTiled}});
  EXPECT_EQ(drivers::egl::inFormatModifiers(wide, kXrgb).value(), (std::vector<std::uint64_t>{kYTiled}));

  auto truncated = blob;
  truncated.resize(truncated.size() - 1);
  EXPECT_FALSE(drivers::egl::inFormatModifiers(truncated, kXrgb));
  EXPECT_FALSE(drivers::egl::inFormatModifiers(std::vector<std::uint8_t>(10), kXrgb));
}

TEST(KmsModifiers, ThePrimaryPlaneOfTheChosenCrtcDecides) {
  KmsResources r = station();
  addPlanes(r);
  const auto first = drivers::egl::planSurface(r, 41);
  EXPECT_EQ(first.modifiers, (std::vector<std::uint64_t>{kLinear, kXTiled})) << first.reason;  // plane 31, not overlay 30
  EXPECT_EQ(first.reason, "primary plane 31's IN_FORMATS");
  EXPECT_EQ(drivers::egl::planSurface(r, 42).modifiers, (std::vector<std::uint64_t>{kYTiled}));  // plane 32
}

TEST(KmsModifiers, ThePlainPathWhereAnythingIsMissing) {
  KmsResources r = station();
  addPlanes(r);
  KmsResources noCap = r;
  noCap.addFb2Modifiers = false;  // drmGetCap(DRM_CAP_ADDFB2_MODIFIERS) 0: older drivers, simpledrm
  EXPECT_TRUE(drivers::egl::planSurface(noCap, 41).modifiers.empty());
  EXPECT_TRUE(mentions({ErrorCode::Io, drivers::egl::planSurface(noCap, 41).reason}, "DRM_CAP_ADDFB2_MODIFIERS"));

  KmsResources noBlob = r;
  noBlob.planes[1].inFormats.clear();  // a plane without the IN_FORMATS property
  EXPECT_TRUE(drivers::egl::planSurface(noBlob, 41).modifiers.empty());
  EXPECT_EQ(drivers::egl::planSurface(noBlob, 41).reason, "primary plane 31 has no IN_FORMATS");

  KmsResources noPrimary = r;
  for (KmsPlane& p : noPrimary.planes) p.primary = false;  // no universal planes: overlays only
  EXPECT_TRUE(drivers::egl::planSurface(noPrimary, 41).modifiers.empty());

  KmsResources invalidOnly = r;
  invalidOnly.planes[1].inFormats = inFormatsBlob({kXrgb}, {{0b1, 0, drivers::egl::kModifierInvalid}});
  EXPECT_TRUE(drivers::egl::planSurface(invalidOnly, 41).modifiers.empty());

  KmsResources garbage = r;
  garbage.planes[1].inFormats.resize(12);
  EXPECT_TRUE(drivers::egl::planSurface(garbage, 41).modifiers.empty());
}

TEST(KmsModifiers, ASurfaceRefusedWithModifiersIsMadePlain) {
  FakeKms io;
  io.gbm = true;
  const drivers::egl::SurfacePlan plan{{kLinear, kXTiled}, "test"};
  EXPECT_TRUE(drivers::egl::createScanoutSurface(io, plan, 800, 600, "/dev/dri/card1").value());
  EXPECT_EQ(io.log, (Log{"createSurface 800x600 0x0000000000000000 0x0100000000000001"}));

  io.log.clear();
  io.refuseModifiers = true;
  EXPECT_FALSE(drivers::egl::createScanoutSurface(io, plan, 800, 600, "/dev/dri/card1").value());
  EXPECT_EQ(io.log, (Log{"createSurface 800x600 0x0000000000000000 0x0100000000000001", "createSurface 800x600"}));

  io.log.clear();
  EXPECT_FALSE(drivers::egl::createScanoutSurface(io, {{}, "no IN_FORMATS"}, 800, 600, "/dev/dri/card1").value());
  EXPECT_EQ(io.log, (Log{"createSurface 800x600"}));

  io.gbm = false;
  EXPECT_FALSE(drivers::egl::createScanoutSurface(io, plan, 800, 600, "/dev/dri/card1"));  // neither works: an error
}

TEST(KmsScanout, FramebuffersCarryTheBuffersModifier) {
  FakeKms io;
  io.bufferModifier = kXTiled;
  drivers::egl::KmsScanout scanout(io, {41, 7, {800, 600, 60, false, 3}, true}, true);
  ASSERT_TRUE(scanout.showFrontBuffer());
  ASSERT_TRUE(scanout.showFrontBuffer());
  EXPECT_TRUE(scanout.framebufferModifiers());
  EXPECT_EQ(io.log, (Log{"lock bo0", "addFB2WithModifiers fb100 0x0100000000000001", "setCrtc 41 fb100 connector 7 800x600@60",
                         "lock bo1", "addFB2WithModifiers fb101 0x0100000000000001", "flip 41 fb101", "flipped",
                         "release bo0"}));
}

TEST(KmsScanout, ARefusedModifierFramebufferFallsBackToAddFb2ForGood) {
  FakeKms io;
  io.bufferModifier = kXTiled;
  io.refuseFbModifiers = true;
  drivers::egl::KmsScanout scanout(io, {41, 7, {800, 600, 60, false, 3}, true}, true);
  ASSERT_TRUE(scanout.showFrontBuffer());
  ASSERT_TRUE(scanout.showFrontBuffer());
  EXPECT_FALSE(scanout.framebufferModifiers());
  EXPECT_EQ(io.log, (Log{"lock bo0", "addFB2WithModifiers fb100 0x0100000000000001", "addFB fb100",
                         "setCrtc 41 fb100 connector 7 800x600@60",  //
                         "lock bo1", "addFB fb101", "flip 41 fb101", "flipped", "release bo0"}));
}

TEST(KmsScanout, ABufferWithoutAnExplicitModifierGetsAPlainFramebuffer) {
  FakeKms io;  // gbm_bo_get_modifier: DRM_FORMAT_MOD_INVALID (implicit layout)
  drivers::egl::KmsScanout scanout(io, {41, 7, {800, 600, 60, false, 3}, true}, true);
  ASSERT_TRUE(scanout.showFrontBuffer());
  EXPECT_EQ(io.log, (Log{"lock bo0", "addFB fb100", "setCrtc 41 fb100 connector 7 800x600@60"}));
}

}  // namespace
}  // namespace imp
