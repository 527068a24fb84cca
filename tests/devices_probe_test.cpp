// `imp devices`' probe output from made-up findings, as each driver formats its own and
// the sections put them together (runtime/core/probe_section.hpp): the text groups a
// camera's nodes like v4l2-ctl and shows what a rig config needs; the JSON carries the same.
#include <gtest/gtest.h>

#include "drivers/gpiod/gpio_probe.hpp"
#include "drivers/hidapi/hid_probe.hpp"
#include "drivers/v4l2/v4l2_probe.hpp"
#include "runtime/core/probe_section.hpp"

namespace imp::drivers {
namespace {

struct HardwareProbe {
  ProbeSection<VideoDeviceInfo> video;
  ProbeSection<HidDeviceInfo> hid;
  ProbeSection<GpioChipInfo> gpio;
};

constexpr ProbeFormat<VideoDeviceInfo> kVideo{videoDevicesText, videoDeviceJson};
constexpr ProbeFormat<HidDeviceInfo> kHid{hidDevicesText, hidDeviceJson};
constexpr ProbeFormat<GpioChipInfo> kGpio{gpioChipsText, gpioChipJson};

// Each section as `imp devices` writes it (runtime/app/hardware_probe.cpp puts them in a row).
std::string probeText(const HardwareProbe& p) {
  std::string out = probeSectionText("Video devices (V4L2)", p.video, "v4l2", kVideo);
  out += probeSectionText("HID devices (hidapi)", p.hid, "hidapi", kHid);
  return out + probeSectionText("GPIO chips (libgpiod)", p.gpio, "gpiod", kGpio);
}

json::Json probeJson(const HardwareProbe& p) {
  json::Json out;
  out["video"] = probeSectionJson(p.video, "devices", kVideo);
  out["hid"] = probeSectionJson(p.hid, "devices", kHid);
  out["gpio"] = probeSectionJson(p.gpio, "chips", kGpio);
  return out;
}

HardwareProbe sample() {
  HardwareProbe p;
  p.video.built = p.hid.built = p.gpio.built = true;
  VideoDeviceInfo cam{"/dev/video0", {"/dev/v4l/by-id/usb-HMD_Left-video-index0"}, "uvcvideo", "HMD Left",
                               "usb-0000:00:14.0-1", true, "video capture", "", {}, {}};
  VideoFrameSize discrete{800, 600, 0, 0, 0, 0, {30, 7.5}, 0, 0};
  VideoFrameSize stepwise{160, 120, 1920, 1080, 16, 8, {}, 0, 0};
  cam.formats = {{"YUYV", "YUYV 4:2:2", false, {discrete}}, {"MJPG", "Motion-JPEG", true, {stepwise}}};
  VideoDeviceInfo meta{"/dev/video1", {}, "uvcvideo", "HMD Left", "usb-0000:00:14.0-1", false,
                                "metadata capture", "", {}, {}};
  VideoDeviceInfo denied{"/dev/video2", {}, "", "", "", false, "", "cannot open: Permission denied", {}, {}};
  cam.controls = {{"exposure", "100 us", 3, 2047, 1, 250, 250, "on"}, {"saturation", "", 0, 255, 1, 128, 180, ""}};
  p.video.found = {cam, meta, denied};
  HidDeviceInfo knob{"/dev/hidraw1", 0x077d, 0x0410, 0x0400, "PM-0042", "Griffin", "PowerMate", {{1, 1}}, 0, "usb"};
  p.hid.found = {knob};
  GpioChipInfo chip{"gpiochip0", "pinctrl-bcm2711", 2, {{0, "GPIO17", "", false, false, false}, {1, "", "", false, false, false}}, ""};
  p.gpio.found = {chip};
  return p;
}

TEST(DevicesProbe, TextGroupsNodesPerCameraAndShowsWhatARigConfigNeeds) {
  const std::string text = probeText(sample());
  for (const char* line : {"Video devices (V4L2):\n  HMD Left (usb-0000:00:14.0-1), uvcvideo:\n    /dev/video0  video capture\n",
                           "      /dev/v4l/by-id/usb-HMD_Left-video-index0\n", "      YUYV  YUYV 4:2:2\n        800x600  30, 7.5 fps\n",
                           "      MJPG  Motion-JPEG (compressed)\n        160x120 - 1920x1080 step 16x8\n",
                           "      controls.exposure: 250 (3..2047 100 us, default 250; auto on)\n",
                           "      controls.saturation: 180 (0..255, default 128)\n",
                           "    /dev/video1  metadata capture (not a camera the v4l2 backend opens)\n",
                           "  /dev/video2: cannot open: Permission denied\n",
                           "  077d:0410  Griffin PowerMate  serial PM-0042\n    /dev/hidraw1  usage 0x0001:0x0001  interface 0  usb\n",
                           "  gpiochip0  [pinctrl-bcm2711]  2 lines\n    line 0  \"GPIO17\"  input\n"})
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n---\n" << text;
  EXPECT_EQ(text.find("line 1"), std::string::npos) << "unnamed free lines are left out";
  EXPECT_EQ(text.find("HMD Left (usb-0000:00:14.0-1), uvcvideo:", text.find("/dev/video0")), std::string::npos)
      << "the metadata node is in its camera's group";
}

TEST(DevicesProbe, EmptyAndMissingSectionsSaySo) {
  HardwareProbe p;
  p.video.built = true;
  p.hid.built = true;
  p.hid.error = "hidapi: hid_init failed";
  const std::string text = probeText(p);
  EXPECT_NE(text.find("Video devices (V4L2): none plugged in\n"), std::string::npos) << text;
  EXPECT_NE(text.find("HID devices (hidapi): hidapi: hid_init failed\n"), std::string::npos) << text;
  EXPECT_NE(text.find("GPIO chips (libgpiod): not probed (this imp was built without the gpiod driver)"), std::string::npos);
  EXPECT_EQ(json::formatJson(probeJson(p)),
            "{\"video\": {\"built\": true, \"devices\": []}, \"hid\": {\"built\": true, \"error\": "
            "\"hidapi: hid_init failed\"}, \"gpio\": {\"built\": false}}");
}

TEST(DevicesProbe, JsonCarriesTheSameFindings) {
  const std::string text = json::formatJson(probeJson(sample()));
  for (const char* part : {"\"path\": \"/dev/video0\", \"links\": [\"/dev/v4l/by-id/usb-HMD_Left-video-index0\"]",
                           "\"fourcc\": \"YUYV\"", "{\"width\": 800, \"height\": 600, \"fps\": [30, 7.5]}",
                           "\"max_width\": 1920",
                           "{\"key\": \"exposure\", \"unit\": \"100 us\", \"min\": 3, \"max\": 2047, \"step\": 1, \"default\": 250, "
                           "\"current\": 250, \"auto\": true}", "\"error\": \"cannot open: Permission denied\"", "\"id\": \"077d:0410\"",
                           "\"usages\": [{\"usage_page\": 1, \"usage\": 1}]", "\"name\": \"gpiochip0\"", "\"lines\": 2",
                           "\"name\": \"GPIO17\""})
    EXPECT_NE(text.find(part), std::string::npos) << part << "\n---\n" << text;
}

}  // namespace
}  // namespace imp::drivers
