// The egl-kms display against a fake KmsIo: which connector, mode and CRTC it picks,
// the buffer sequence of each frame (SetCrtc first, then PageFlip; a buffer released
// only after the next flip; one framebuffer per GBM buffer) and its config errors -
// no GPU and no /dev/dri needed.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "drivers/egl/kms_scanout.hpp"
#include "drivers/egl/kms_select.hpp"
#include "drivers/egl/register_egl.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp {
namespace {

using drivers::egl::KmsBuffer;
using drivers::egl::KmsConnector;
using drivers::egl::KmsMode;
using drivers::egl::KmsResources;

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
  std::set<std::string> devices = {"/dev/dri/card0"};
  KmsResources res = station();
  bool flipCompletes = true;
  bool asyncFlips = true;
  std::vector<std::string> log;
  std::set<int> locked;

  Status open(const std::string& path) override {
    log.push_back("open " + path);
    if (devices.count(path) == 0) return fail(ErrorCode::Disconnected, "cannot open " + path + ": No such file or directory");
    return {};
  }
  Result<KmsResources> resources() override { return res; }
  Status createSurface(int w, int h) override {
    log.push_back("createSurface " + std::to_string(w) + "x" + std::to_string(h));
    return fail(ErrorCode::Unsupported, "the fake has no GBM");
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
  Result<std::uint32_t> addFramebuffer(KmsBuffer b) override {
    const std::uint32_t fb = 100 + static_cast<std::uint32_t>(index(b));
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

// Through the registry, as a rig config opens it.
Result<std::unique_ptr<Display>> openKms(FakeKms& fake, const std::string& body) {
  DeviceRegistry registry;
  drivers::registerEglDisplays(registry, [&fake] {
    auto io = std::make_unique<FakeKms>();
    io->devices = fake.devices;
    io->res = fake.res;
    return io;
  });
  const ParamNode node = displayNode("    backend: egl-kms\n" + body);
  static const ParamNode config;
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
  EXPECT_EQ(connector.error().code, ErrorCode::NotFound);
  EXPECT_TRUE(mentions(connector.error(), "display (egl-kms): rig.yaml:4: devices.display.connector")) << connector.error().message;
  auto mode = openKms(fake, "    mode: 1080p\n");
  ASSERT_FALSE(mode);
  EXPECT_TRUE(mentions(mode.error(), "devices.display.mode")) << mode.error().message;
}

TEST(KmsDisplay, OpensTheChosenOutputUpToTheGbmSurface) {
  // The fake stops at GBM; what it was asked until then is the selection at work.
  DeviceRegistry registry;
  Log log;
  drivers::registerEglDisplays(registry, [&log] {
    struct Logging final : drivers::egl::KmsIo {
      explicit Logging(Log& l) : log(l) {}
      Log& log;
      FakeKms fake;
      Status open(const std::string& p) override { return fake.open(p); }
      Result<KmsResources> resources() override { return fake.resources(); }
      Status createSurface(int w, int h) override {
        auto s = fake.createSurface(w, h);
        log = fake.log;
        return s;
      }
      void* gbmDevice() override { return nullptr; }
      void* gbmSurface() override { return nullptr; }
      KmsBuffer lockFrontBuffer() override { return nullptr; }
      void releaseBuffer(KmsBuffer) override {}
      std::uint32_t cachedFramebuffer(KmsBuffer) override { return 0; }
      void cacheFramebuffer(KmsBuffer, std::uint32_t) override {}
      Result<std::uint32_t> addFramebuffer(KmsBuffer) override { return 0u; }
      Status saveCrtc(std::uint32_t c) override { return fake.saveCrtc(c); }
      Status setCrtc(std::uint32_t, std::uint32_t, std::uint32_t, const KmsMode&) override { return {}; }
      Status pageFlip(std::uint32_t, std::uint32_t, bool) override { return {}; }
      Result<bool> waitForFlip(int) override { return true; }
      void restoreCrtc() override {}
    };
    return std::make_unique<Logging>(log);
  });
  const ParamNode node = displayNode("    backend: egl-kms\n    connector: HDMI-A-1\n    mode: 800x600@60\n");
  const ParamNode config;
  RigContext context;
  auto d = registry.create<Display>({"display", node, context});
  ASSERT_FALSE(d);
  EXPECT_TRUE(mentions(d.error(), "the fake has no GBM")) << d.error().message;
  EXPECT_EQ(log, (Log{"open /dev/dri/card0", "saveCrtc 41", "createSurface 800x600"}));
}

}  // namespace
}  // namespace imp
