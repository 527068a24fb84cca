// The V4L2 backend against a fake device that answers as uvcvideo does (fake_uvcvideo.hpp):
// the negotiation and mmap streaming sequence, the rate read back, controls with their auto
// modes, error-flagged buffers, YUYV conversion, stereo pairing by timestamp and buffers
// queued back after use - no camera needed.
#include <gtest/gtest.h>
#include <linux/videodev2.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <deque>
#include <iostream>
#include <map>
#include <random>
#include <algorithm>
#include <opencv2/imgcodecs.hpp>

#include "drivers/v4l2/mjpeg_frame.hpp"
#include "drivers/v4l2/frame_convert.hpp"
#include "drivers/v4l2/stereo_pairer.hpp"
#include "drivers/v4l2/v4l2_probe.hpp"
#include "drivers/v4l2/v4l2_stereo_camera.hpp"
#include "fake_uvcvideo.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp {
namespace {

using fake::FakeCamera;
using fake::FakeV4l2;

struct Opened {
  std::shared_ptr<FakeV4l2> fake = std::make_shared<FakeV4l2>();
  TimestampNs now = 0;  // the clock the reopening back-off reads
  Result<std::unique_ptr<StereoCamera>> camera = fail(ErrorCode::Internal, "not opened");
};

void open(Opened& o, const std::string& extra = "", const std::string& controls = "{saturation: 180, exposure: 150}") {
  DeviceRegistry registry;
  auto fake = o.fake;
  drivers::registerV4l2Camera(registry, [fake] { return fake; }, [&o] { return o.now; });
  const std::string yaml = "backend: v4l2\nleft: {device: /dev/video0}\nright: {device: /dev/video2}\n"
                           "calibration: " + std::string(IMP_TEST_CONFIG_DIR) + "/calibration/sim-stereo.yaml\n" +
                           "controls: " + controls + "\n" + extra;
  static ParamNode node;
  node = *config::parseYaml(yaml, "rig.yaml");
  static const ParamNode root;
  static RigContext context;
  o.camera = registry.create<StereoCamera>({"camera", node, context});
}

TEST(V4l2Camera, NegotiatesStreamsPairsAndQueuesBuffersBack) {
  Opened o;
  open(o);
  ASSERT_TRUE(o.camera) << o.camera.error().message;
  FakeCamera& left = o.fake->cams.at(10);
  EXPECT_EQ(left.pixfmt, V4L2_PIX_FMT_YUYV);
  EXPECT_EQ(left.buffers.size(), 4u);
  EXPECT_EQ(left.control(V4L2_CID_SATURATION), 180);  // §6.5.2: saturation up for the glove
  EXPECT_EQ(left.ioctls.front(), static_cast<std::uint32_t>(VIDIOC_QUERYCAP));
  o.fake->cams.at(11).offsetNs = 2'000'000;  // the right camera runs 2 ms late: within tolerance
  ASSERT_TRUE((*o.camera)->start());
  EXPECT_EQ(left.queued.size(), 4u);  // every buffer queued at start
  for (int i = 0; i < 5; ++i) {
    auto lease = (*o.camera)->acquire(1'000'000'000);
    ASSERT_TRUE(lease) << lease.error().message;
    EXPECT_EQ((*lease)->timestampRight - (*lease)->timestampLeft, 2'000'000);
    EXPECT_EQ((*lease)->sequence, static_cast<std::uint64_t>(i));
    EXPECT_EQ((*lease)->left.format, PixelFormat::Bgr8);
    const std::uint8_t* px = (*lease)->left.data;
    EXPECT_NEAR(px[0], 121, 3);  // YUYV grey 120 -> BGR ~121 each
    EXPECT_EQ(left.queued.size(), 4u);  // converted and queued back at once
  }
  ASSERT_TRUE((*o.camera)->stop());
}

TEST(V4l2Camera, FramesTooFarApartAreCountedUnpaired) {
  Opened o;
  open(o, "pair_tolerance_ms: 1\n");
  ASSERT_TRUE(o.camera);
  o.fake->cams.at(11).offsetNs = 20'000'000;  // 20 ms apart: never a pair within 1 ms
  ASSERT_TRUE((*o.camera)->start());
  auto lease = (*o.camera)->acquire(50'000'000);
  ASSERT_FALSE(lease);
  EXPECT_EQ(lease.error().code, ErrorCode::Timeout);
}

TEST(V4l2Camera, BadDeviceOrConfigNamesTheKey) {
  Opened missing;
  open(missing, "");
  missing.fake->paths.erase("/dev/video2");
  open(missing);
  ASSERT_FALSE(missing.camera);
  EXPECT_NE(missing.camera.error().message.find("right"), std::string::npos) << missing.camera.error().message;
  EXPECT_NE(missing.camera.error().message.find("/dev/video2: cannot open"), std::string::npos);
  Opened badFormat;
  open(badFormat, "format: H264\n");
  ASSERT_FALSE(badFormat.camera);
  EXPECT_NE(badFormat.camera.error().message.find("format: expected YUYV or MJPG"), std::string::npos);
  Opened mjpeg;
  open(mjpeg, "format: MJPG\n");
  ASSERT_FALSE(mjpeg.camera);  // the fake offers only YUYV: the negotiation says so
  EXPECT_NE(mjpeg.camera.error().message.find("asked for MJPG"), std::string::npos) << mjpeg.camera.error().message;
}

// Acquires one frame; `stereo` says whether both eyes must be there, else the left alone.
void expectFrame(StereoCamera& camera, bool stereo, std::uint64_t monoTotal) {
  auto lease = camera.acquire(1'000'000'000);
  ASSERT_TRUE(lease) << lease.error().message;
  EXPECT_NE((*lease)->left.data, nullptr);
  EXPECT_EQ((*lease)->right.empty(), !stereo);
  EXPECT_EQ((*lease)->right.data == nullptr, !stereo);
  EXPECT_EQ((*lease)->monoTotal, monoTotal);
  if (!stereo) {
    EXPECT_EQ((*lease)->timestampRight, (*lease)->timestampLeft);  // the present eye's
  }
}

TEST(V4l2Camera, AVanishedEyeIsReopenedWithBackoffWhileTheOtherGoesOnMono) {
  Opened o;
  open(o, "reopen_backoff_s: [0.25, 1]\n");
  ASSERT_TRUE(o.camera) << o.camera.error().message;
  StereoCamera& camera = **o.camera;
  FakeCamera& right = o.fake->at("/dev/video2");
  ASSERT_TRUE(camera.start());
  expectFrame(camera, true, 0);
  right.unplugged = true;  // the right camera's USB cable comes out
  for (std::uint64_t i = 1; i <= 3; ++i) expectFrame(camera, false, i);
  EXPECT_EQ(right.opens, 1);  // not retried before the first back-off (0.25 s) has passed
  // The tries come at 0.25 s, then 0.5 s later, then capped at 1 s apart: 0.25, 0.75, 1.75, 2.75.
  const std::pair<double, int> schedule[] = {{0.24, 1}, {0.25, 2}, {0.5, 2}, {0.74, 2}, {0.75, 3},
                                             {1.5, 3},  {1.75, 4}, {2.7, 4}};
  std::uint64_t mono = 3;
  for (auto [t, opens] : schedule) {
    o.now = secondsToNs(t);
    expectFrame(camera, false, ++mono);
    EXPECT_EQ(right.opens, opens) << "at t = " << t << " s";
  }
  right.unplugged = false;  // plugged back: reopened at the next due try, same mode, streaming
  right.sequence = o.fake->at("/dev/video0").sequence;  // its timestamps: the same monotonic clock
  o.now = secondsToNs(2.75);
  expectFrame(camera, true, mono);
  EXPECT_EQ(right.opens, 5);
  EXPECT_EQ(right.pixfmt, V4L2_PIX_FMT_YUYV);
  EXPECT_TRUE(right.streaming);
  EXPECT_EQ(right.control(V4L2_CID_SATURATION), 180);
  for (int i = 0; i < 3; ++i) expectFrame(camera, true, mono);  // stereo again
  EXPECT_EQ(right.queued.size(), 4u);
  ASSERT_TRUE(camera.stop());
}

TEST(V4l2Camera, BothEyesGoneIsDisconnectedUntilOneComesBack) {
  Opened o;
  open(o);
  ASSERT_TRUE(o.camera);
  StereoCamera& camera = **o.camera;
  ASSERT_TRUE(camera.start());
  o.fake->at("/dev/video0").unplugged = o.fake->at("/dev/video2").unplugged = true;
  auto lease = camera.acquire(20'000'000);
  ASSERT_FALSE(lease);
  EXPECT_EQ(lease.error().code, ErrorCode::Disconnected);
  EXPECT_NE(lease.error().message.find("both cameras are gone"), std::string::npos) << lease.error().message;
  o.fake->at("/dev/video0").unplugged = false;
  o.now = secondsToNs(0.25);  // the default back-off: first try after 0.25 s
  auto left = camera.acquire(1'000'000'000);
  ASSERT_TRUE(left) << left.error().message;
  EXPECT_FALSE((*left)->left.empty());
  EXPECT_TRUE((*left)->right.empty());
}

TEST(V4l2Camera, BadReopenBackoffNamesTheKey) {
  Opened o;
  open(o, "reopen_backoff_s: [2, 1]\n");
  ASSERT_FALSE(o.camera);
  EXPECT_NE(o.camera.error().message.find("reopen_backoff_s: expected [first, max]"), std::string::npos)
      << o.camera.error().message;
}

// uvcvideo refuses a manual exposure or white balance while its auto mode is on (EACCES):
// the backend turns the auto modes off in the same S_EXT_CTRLS, ahead of the values.
TEST(V4l2Camera, ManualExposureAndWhiteBalanceTakeEffectWithTheirAutoModesOff) {
  FakeV4l2 strict;  // the fake is as strict as the kernel: a plain write under auto fails
  strict.cams[10];
  v4l2_control exposure{V4L2_CID_EXPOSURE_ABSOLUTE, 150};
  EXPECT_NE(strict.ioctl(10, VIDIOC_S_CTRL, &exposure), 0);
  EXPECT_EQ(errno, EACCES);
  Opened o;
  open(o, "", "{exposure: 150, white_balance: 4655, saturation: 180}");
  ASSERT_TRUE(o.camera) << o.camera.error().message;
  for (int fd : {10, 11}) {
    const FakeCamera& c = o.fake->cams.at(fd);
    EXPECT_EQ(c.control(V4L2_CID_EXPOSURE_AUTO), V4L2_EXPOSURE_MANUAL);
    EXPECT_EQ(c.control(V4L2_CID_EXPOSURE_ABSOLUTE), 150);
    EXPECT_EQ(c.control(V4L2_CID_AUTO_WHITE_BALANCE), 0);
    EXPECT_EQ(c.control(V4L2_CID_WHITE_BALANCE_TEMPERATURE), 4660);  // the camera's step is 10 K
    EXPECT_EQ(c.control(V4L2_CID_EXPOSURE_AUTO_PRIORITY), 0);        // the rate stays fixed in low light
    EXPECT_EQ(c.control(V4L2_CID_SATURATION), 180);
    EXPECT_EQ(std::count(c.ioctls.begin(), c.ioctls.end(), static_cast<std::uint32_t>(VIDIOC_S_EXT_CTRLS)), 1);
    EXPECT_EQ(std::count(c.ioctls.begin(), c.ioctls.end(), static_cast<std::uint32_t>(VIDIOC_S_CTRL)), 0);
  }
  Opened untouched;  // no exposure configured: the camera's auto exposure is left alone
  open(untouched, "", "{saturation: 180}");
  ASSERT_TRUE(untouched.camera) << untouched.camera.error().message;
  EXPECT_EQ(untouched.fake->cams.at(10).control(V4L2_CID_EXPOSURE_AUTO), 3);
}

TEST(V4l2Camera, AControlTheCameraLacksOrCannotTakeNamesTheKey) {
  Opened range;
  open(range, "", "{exposure: 5000}");
  ASSERT_FALSE(range.camera);
  EXPECT_NE(range.camera.error().message.find("controls.exposure: 5000 is outside /dev/video0's range 3..2047 "
                                              "(units of 100 us)"),
            std::string::npos)
      << range.camera.error().message;
  Opened missing;
  missing.fake->cams[10].controls.erase(V4L2_CID_GAIN);
  open(missing, "", "{gain: 10}");
  ASSERT_FALSE(missing.camera);
  EXPECT_NE(missing.camera.error().message.find("controls.gain: /dev/video0 has no such control"), std::string::npos)
      << missing.camera.error().message;
  Opened noAuto;  // a camera with manual exposure only: nothing to turn off, the value is set
  for (int fd : {10, 11}) {
    noAuto.fake->cams[fd].controls.erase(V4L2_CID_EXPOSURE_AUTO);
    noAuto.fake->cams[fd].controls.at(V4L2_CID_EXPOSURE_ABSOLUTE).master = 0;
  }
  open(noAuto, "", "{exposure: 100}");
  ASSERT_TRUE(noAuto.camera) << noAuto.camera.error().message;
  EXPECT_EQ(noAuto.fake->cams.at(10).control(V4L2_CID_EXPOSURE_ABSOLUTE), 100);
}

TEST(V4l2Camera, TheRateInForceIsReadBackReportedAndSetsThePairing) {
  Opened o;
  open(o, "fps: 25\n");  // the camera lists 30 and 15 fps at 800x600: it takes 30
  ASSERT_TRUE(o.camera) << o.camera.error().message;
  EXPECT_DOUBLE_EQ((*o.camera)->mode().fps, 30.0);
  EXPECT_NE((*o.camera)->describe().find("@ 30 Hz"), std::string::npos);
  Opened apart;  // the right camera has 15 fps only: the eyes could not pair every frame
  apart.fake->cams[11].sizes = {{800, 600, {15}}};
  open(apart);
  ASSERT_FALSE(apart.camera);
  EXPECT_NE(apart.camera.error().message.find("the cameras run at different rates (left 30"), std::string::npos)
      << apart.camera.error().message;
}

TEST(V4l2Camera, ErrorFlaggedBuffersAreRequeuedUnseenAndCounted) {
  Opened o;
  open(o);
  ASSERT_TRUE(o.camera) << o.camera.error().message;
  FakeCamera& left = o.fake->cams.at(10);
  left.errorSequences = {1, 2};
  ASSERT_TRUE((*o.camera)->start());
  std::uint64_t dropped = 0;
  for (int i = 0; i < 4; ++i) {
    auto lease = (*o.camera)->acquire(1'000'000'000);
    ASSERT_TRUE(lease) << lease.error().message;
    EXPECT_FALSE((*lease)->right.empty());
    EXPECT_EQ(left.queued.size(), 4u);  // the damaged buffers went back to the driver
    dropped = (*lease)->droppedTotal;
  }
  EXPECT_GE(dropped, 2u);  // the two damaged frames, and the right frames they left unpaired
  EXPECT_GE(left.sequence, 6u);
}

TEST(V4l2Camera, EioAtStreamOnIsTheUsbBandwidthNotAnUnpluggedCamera) {
  Opened o;
  open(o);
  ASSERT_TRUE(o.camera) << o.camera.error().message;
  o.fake->cams.at(11).bandwidthShort = true;
  auto started = (*o.camera)->start();
  ASSERT_FALSE(started);
  EXPECT_EQ(started.error().code, ErrorCode::Unsupported);
  EXPECT_NE(started.error().message.find("/dev/video2: VIDIOC_STREAMON: not enough USB bandwidth for 800x600 (YUYV)"),
            std::string::npos)
      << started.error().message;
}

// Two free-running cameras start at any phase to each other; with the default tolerance
// (half the period read back, plus 1 ms) every phase pairs from the first frames on.
TEST(V4l2Camera, PairsAtEveryPhaseOfTwoFreeRunningCameras) {
  for (TimestampNs phase = 0; phase < 33'333'333; phase += 1'000'000) {
    Opened o;
    open(o);
    ASSERT_TRUE(o.camera) << o.camera.error().message;
    o.fake->cams.at(11).offsetNs = phase;
    ASSERT_TRUE((*o.camera)->start());
    for (int i = 0; i < 6; ++i) {
      auto lease = (*o.camera)->acquire(200'000'000);
      ASSERT_TRUE(lease) << "phase " << phase / 1e6 << " ms: " << lease.error().message;
      ASSERT_FALSE((*lease)->right.empty());
      EXPECT_LE(std::abs((*lease)->timestampRight - (*lease)->timestampLeft), 17'666'667) << phase;
      EXPECT_LE((*lease)->droppedTotal, 1u) << "phase " << phase / 1e6 << " ms";
    }
  }
}

// A UVC transfer cut short still "decodes" in libjpeg (grey below the cut): without its
// end marker the frame is refused; zero padding after the marker is fine.
TEST(MjpegFrame, ACutOrForeignFrameIsRefusedAndAPaddedOneDecodes) {
  cv::Mat image(48, 64, CV_8UC3, cv::Scalar(30, 120, 200));
  std::vector<std::uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", image, jpeg));
  cv::Mat out(48, 64, CV_8UC3);
  EXPECT_TRUE(drivers::decodeMjpegFrame(jpeg.data(), jpeg.size(), out, "/dev/video0"));
  std::vector<std::uint8_t> padded = jpeg;
  padded.resize(jpeg.size() + 300, 0);
  EXPECT_TRUE(drivers::decodeMjpegFrame(padded.data(), padded.size(), out, "/dev/video0"));
  auto cut = drivers::decodeMjpegFrame(jpeg.data(), jpeg.size() / 2, out, "/dev/video0");
  ASSERT_FALSE(cut);
  EXPECT_NE(cut.error().message.find("/dev/video0: MJPEG frame of"), std::string::npos) << cut.error().message;
  EXPECT_NE(cut.error().message.find("cut short"), std::string::npos) << cut.error().message;
  const std::uint8_t text[] = "hello, not a jpeg";
  auto foreign = drivers::decodeMjpegFrame(text, sizeof text, out, "/dev/video0");
  ASSERT_FALSE(foreign);
  EXPECT_NE(foreign.error().message.find("no start marker"), std::string::npos);
  cv::Mat wrongSize(10, 10, CV_8UC3);
  auto wrong = drivers::decodeMjpegFrame(jpeg.data(), jpeg.size(), wrongSize, "/dev/video0");
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().message.find("declares 64x48, the camera was set to 10x10"), std::string::npos)
      << wrong.error().message;
}

// Found by fuzzing: 47 bytes whose frame header declares 62983 x 16400 pixels made libjpeg
// allocate 3 GB. The header is read first and refused; so is a frame with no header at all.
TEST(MjpegFrame, AHeaderDeclaringAnotherSizeIsRefusedBeforeDecoding) {
  const std::vector<std::uint8_t> huge = {
      0xff, 0xd8, 0xff, 0xe0, 0x00, 0x0a, 0x0a, 0xa0, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0xff, 0xc0, 0x00,
      0x11, 0x08, 0xf6, 0x07, 0x40, 0x10, 0x03, 0x01, 0x22, 0xf6, 0x02, 0x11, 0x01, 0x03, 0x11, 0x00, 0xff,
      0xda, 0x00, 0x0c, 0x03, 0x01, 0x00, 0x02, 0x15, 0x03, 0xf3, 0x9f, 0xff, 0xd9};
  cv::Mat out(8, 16, CV_8UC3);
  auto s = drivers::decodeMjpegFrame(huge.data(), huge.size(), out, "/dev/video0");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("declares 16400x62983, the camera was set to 16x8"), std::string::npos)
      << s.error().message;
  const std::vector<std::uint8_t> headerless = {0xff, 0xd8, 0xff, 0xda, 0x00, 0x02, 0x00, 0xff, 0xd9};
  auto none = drivers::decodeMjpegFrame(headerless.data(), headerless.size(), out, "/dev/video0");
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("no readable frame header (SOF)"), std::string::npos) << none.error().message;
}

TEST(ReopenBackoff, DoublesUpToTheMaximum) {
  drivers::ReopenBackoff b(100, 350);
  b.lost(1000);
  EXPECT_FALSE(b.due(1099));
  EXPECT_TRUE(b.due(1100));
  for (TimestampNs delay : {200, 350, 350}) {
    b.failed(b.nextTryAt());
    EXPECT_EQ(b.delay(), delay);
  }
  b.lost(5000);  // a new loss starts from the first delay again
  EXPECT_EQ(b.nextTryAt(), 5100);
}

TEST(V4l2Probe, ListsNodesWithLinksFormatsSizesAndRates) {
  FakeV4l2 fake;
  fake.paths["/dev/video1"] = 12;
  fake.cams[12].metadata = true;
  fake.paths["/dev/video10"] = 13;
  fake.denied["/dev/video3"] = EACCES;
  fake.nodes.devices = {"/dev/video10", "/dev/video2", "/dev/video0", "/dev/video1", "/dev/video3"};
  fake.nodes.links = {{"/dev/v4l/by-path/pci-0000:00:14.0-usb-0:1:1.0-video-index0", "/dev/video0"},
                      {"/dev/v4l/by-id/usb-HMD_Left-video-index0", "/dev/video0"},
                      {"/dev/v4l/by-id/usb-HMD_Right-video-index0", "/dev/video2"}};
  const auto found = drivers::probeVideoDevices(fake);
  ASSERT_EQ(found.size(), 5u);
  const char* order[] = {"/dev/video0", "/dev/video1", "/dev/video2", "/dev/video3", "/dev/video10"};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(found[i].path, order[i]);
  const drivers::VideoDeviceInfo& left = found[0];
  EXPECT_EQ(left.links, (std::vector<std::string>{"/dev/v4l/by-id/usb-HMD_Left-video-index0",
                                                  "/dev/v4l/by-path/pci-0000:00:14.0-usb-0:1:1.0-video-index0"}));
  EXPECT_EQ(left.driver, "uvcvideo");
  EXPECT_EQ(left.card, "HMD Camera 10");
  EXPECT_EQ(left.bus, "usb-0000:00:14.0-1");
  EXPECT_TRUE(left.capture);
  EXPECT_EQ(left.kind, "video capture");
  ASSERT_EQ(left.formats.size(), 2u);
  const drivers::VideoFormat& yuyv = left.formats[0];
  EXPECT_EQ(yuyv.fourcc, "YUYV");
  EXPECT_EQ(yuyv.description, "YUYV 4:2:2");
  EXPECT_FALSE(yuyv.compressed);
  ASSERT_EQ(yuyv.sizes.size(), 2u);
  EXPECT_TRUE(yuyv.sizes[0].discrete());
  EXPECT_EQ(yuyv.sizes[0].width, 800u);
  EXPECT_EQ(yuyv.sizes[0].fps, (std::vector<double>{30, 15}));
  EXPECT_EQ(yuyv.sizes[1].height, 480u);
  EXPECT_TRUE(yuyv.sizes[1].fps.empty());
  EXPECT_DOUBLE_EQ(yuyv.sizes[1].minFps, 5);
  EXPECT_DOUBLE_EQ(yuyv.sizes[1].maxFps, 60);
  const drivers::VideoFormat& mjpg = left.formats[1];
  EXPECT_EQ(mjpg.fourcc, "MJPG");
  EXPECT_TRUE(mjpg.compressed);
  ASSERT_EQ(mjpg.sizes.size(), 1u);
  EXPECT_FALSE(mjpg.sizes[0].discrete());
  EXPECT_EQ(mjpg.sizes[0].maxWidth, 1920u);
  EXPECT_EQ(mjpg.sizes[0].stepHeight, 8u);
  ASSERT_EQ(left.controls.size(), 4u);
  EXPECT_EQ(left.controls[0].key, "exposure");
  EXPECT_EQ(left.controls[0].unit, "100 us");
  EXPECT_EQ(left.controls[0].maximum, 2047);
  EXPECT_EQ(left.controls[0].autoMode, "on");  // a UVC camera powers up in auto exposure
  EXPECT_EQ(left.controls[1].key, "white_balance");
  EXPECT_EQ(left.controls[1].current, 4000);
  EXPECT_FALSE(found[1].capture);  // the UVC metadata node
  EXPECT_EQ(found[1].kind, "metadata capture");
  EXPECT_TRUE(found[1].formats.empty());
  EXPECT_EQ(found[2].links.size(), 1u);
  EXPECT_NE(found[3].error.find("Permission denied"), std::string::npos) << found[3].error;
  EXPECT_TRUE(found[4].error.empty());
  for (std::uint32_t req : fake.cams.at(10).ioctls)  // probing sets no format and maps nothing
    EXPECT_TRUE(req == VIDIOC_QUERYCAP || req == VIDIOC_ENUM_FMT || req == VIDIOC_ENUM_FRAMESIZES ||
                req == VIDIOC_ENUM_FRAMEINTERVALS || req == VIDIOC_QUERYCTRL || req == VIDIOC_G_CTRL)
        << std::hex << req;
  EXPECT_TRUE(drivers::probeVideoDevices(*std::make_shared<FakeV4l2>()).empty());  // nothing plugged in
}

TEST(StereoPairer, PairsNearestAndDropsStaleFrames) {
  drivers::StereoPairer p(5'000'000);
  EXPECT_FALSE(p.offer({0, 0, 100'000'000}).pair);
  auto r = p.offer({1, 0, 102'000'000});
  ASSERT_TRUE(r.pair);
  EXPECT_EQ(r.pair->first.eye, 0);
  EXPECT_EQ(p.offer({0, 1, 200'000'000}).unpaired.size(), 0u);
  r = p.offer({0, 2, 233'000'000});  // a newer left frame supersedes the waiting one
  ASSERT_EQ(r.unpaired.size(), 1u);
  EXPECT_EQ(r.unpaired[0].index, 1);
  r = p.offer({1, 1, 250'000'000});  // 17 ms after the left one: the older (left) is stale
  EXPECT_FALSE(r.pair);
  ASSERT_EQ(r.unpaired.size(), 1u);
  EXPECT_EQ(r.unpaired[0].eye, 0);
  EXPECT_EQ(p.unpairedCount(), 2u);
}

// Frames per eye paired by the pairer over random start-up phases of two 30 Hz cameras, with
// +-0.5 ms timestamp jitter and 0-3 ms dequeue latency (frames offered in arrival order).
struct PhaseRun {
  int pairs = 0;
  TimestampNs worstGap = 0;
};

PhaseRun pairOver(TimestampNs phase, TimestampNs tolerance, std::mt19937& rng, int frames) {
  const TimestampNs period = 33'333'333;
  std::uniform_int_distribution<TimestampNs> jitter(-500'000, 500'000), latency(0, 3'000'000);
  std::vector<std::pair<TimestampNs, drivers::PairCandidate>> arrivals;
  for (int n = 0; n < frames; ++n)
    for (int eye = 0; eye < 2; ++eye) {
      const TimestampNs t = 1'000'000'000 + n * period + (eye ? phase : 0) + jitter(rng);
      arrivals.push_back({t + latency(rng), {eye, n, t}});
    }
  std::sort(arrivals.begin(), arrivals.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  drivers::StereoPairer pairer(tolerance);
  PhaseRun run;
  for (const auto& a : arrivals)
    if (auto r = pairer.offer(a.second); r.pair) {
      ++run.pairs;
      run.worstGap = std::max(run.worstGap, std::abs(r.pair->second.timestamp - r.pair->first.timestamp));
    }
  return run;
}

TEST(StereoPairer, PairsEveryPhaseOfTwoFreeRunningCamerasWithHalfThePeriod) {
  std::mt19937 rng(32);
  std::uniform_int_distribution<TimestampNs> anyPhase(0, 33'333'332);
  const TimestampNs halfPeriodPlusJitter = 16'666'667 + 1'000'000;
  int neverPaired = 0, neverPairedOld = 0;
  const int frames = 30;
  for (int i = 0; i < 1000; ++i) {
    const TimestampNs phase = anyPhase(rng);
    const PhaseRun run = pairOver(phase, halfPeriodPlusJitter, rng, frames);
    // Every frame but the first (its partner may precede the start) and one lost if the
    // jitter moves the phase across half a period once.
    EXPECT_GE(run.pairs, frames - 2) << "phase " << phase / 1e6 << " ms";
    EXPECT_LE(run.worstGap, halfPeriodPlusJitter);
    neverPaired += run.pairs == 0;
    neverPairedOld += pairOver(phase, 8'000'000, rng, frames).pairs == 0;  // the old fixed 8 ms
  }
  std::cout << "of 1000 phases, never paired: " << neverPaired << " with half the period + 1 ms, " << neverPairedOld
            << " with 8 ms\n";
  EXPECT_EQ(neverPaired, 0);
  // The test can fail: with 8 ms about half of all phases never pair ((33.3 - 16) / 33.3).
  EXPECT_GT(neverPairedOld, 400) << neverPairedOld;
  EXPECT_LT(neverPairedOld, 640) << neverPairedOld;
}

// What the camera_frames fuzzer found (its corpus keeps the inputs): frames that made
// OpenCV throw are errors naming the device.
TEST(V4l2FrameConvert, FramesOpenCvWouldThrowOnAreErrors) {
  using drivers::FrameGeometry;
  const std::vector<std::uint8_t> grey(8 * 2 * 4, 128);
  cv::Mat out(4, 8, CV_8UC3);
  auto ok = drivers::convertFrame({V4L2_PIX_FMT_YUYV, 8, 4, 16}, grey.data(), grey.size(), "/dev/video0", out);
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(out.size(), cv::Size(8, 4));
  auto stride = drivers::convertFrame({V4L2_PIX_FMT_YUYV, 8, 4, 10}, grey.data(), grey.size(), "/dev/video0", out);
  ASSERT_FALSE(stride);
  EXPECT_NE(stride.error().message.find("/dev/video0: YUYV 8x4 cannot have 10 bytes per line"), std::string::npos);
  auto empty = drivers::convertFrame({V4L2_PIX_FMT_MJPEG, 8, 4, 0}, grey.data(), 0, "/dev/video0", out);
  ASSERT_FALSE(empty);
  EXPECT_NE(empty.error().message.find("empty MJPEG frame"), std::string::npos);
  const std::uint8_t png[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  auto other = drivers::convertFrame({V4L2_PIX_FMT_MJPEG, 8, 4, 0}, png, sizeof png, "/dev/video0", out);
  ASSERT_FALSE(other);
  EXPECT_NE(other.error().message.find("not a JPEG"), std::string::npos);
}

}  // namespace
}  // namespace imp
