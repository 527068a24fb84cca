#include "drivers/hidapi/hid_devices.hpp"

#include <charconv>
#include <cmath>

#include "drivers/hidapi/hid_report.hpp"
#include "hal/encoder_counter.hpp"
#include "hal/switch_debouncer.hpp"

namespace imp::drivers {
namespace {

// Reads the device's reports once and hands each reader its own copy.
class HidReportPump {
 public:
  explicit HidReportPump(std::unique_ptr<HidSource> source) : source_(std::move(source)) {}
  int subscribe() {
    queues_.emplace_back();
    return static_cast<int>(queues_.size()) - 1;
  }
  Status take(int reader, std::vector<HidInputReport>& out) {
    incoming_.clear();
    auto n = source_->read(incoming_);
    if (!n) return std::unexpected(n.error());
    for (auto& q : queues_) q.insert(q.end(), incoming_.begin(), incoming_.end());
    out.swap(queues_[static_cast<std::size_t>(reader)]);
    queues_[static_cast<std::size_t>(reader)].clear();
    return {};
  }
  std::string describe() const { return source_->describe(); }

 private:
  std::unique_ptr<HidSource> source_;
  std::vector<std::vector<HidInputReport>> queues_;
  std::vector<HidInputReport> incoming_;
};

// What a glove's switch and knob share: the lifecycle that polls, and a subscription of
// its own to the device's reports (both read the one hidraw node).
struct HidReports {
  HidReports(std::string name, std::shared_ptr<HidReportPump> reportPump, HidReportLayout reportLayout)
      : life(std::move(name)), pump(std::move(reportPump)), reader(pump->subscribe()), layout(reportLayout) {}
  // The reports since this reader's last poll (the device must run).
  Result<const std::vector<HidInputReport>*> poll() {
    if (auto s = life.require(DeviceState::Running, "poll"); !s) return std::unexpected(s.error());
    if (auto s = pump->take(reader, reports); !s) return std::unexpected(s.error());
    return &reports;
  }

  Lifecycle life;
  std::shared_ptr<HidReportPump> pump;
  int reader;
  HidReportLayout layout;
  std::vector<HidInputReport> reports;
};

class HidSwitch final : public Switch {
 public:
  HidSwitch(std::string name, std::shared_ptr<HidReportPump> pump, HidReportLayout layout, TimestampNs debounceNs)
      : in_(std::move(name), std::move(pump), layout), debounceNs_(debounceNs), debouncer_(debounceNs) {}
  DeviceState state() const override { return in_.life.state(); }
  Status start() override { return in_.life.toRunning(); }
  Status stop() override { return in_.life.toStopped(); }
  std::string describe() const override {
    return "HID switch (byte " + std::to_string(in_.layout.switchByte) + " bit " + std::to_string(in_.layout.switchBit) +
           ") on " + in_.pump->describe();
  }
  SwitchInfo info() const override { return {debounceNs_}; }
  bool pressed() const override { return debouncer_.pressed(); }
  Result<std::size_t> poll(std::vector<SwitchEvent>& out) override {
    auto reports = in_.poll();
    if (!reports) return std::unexpected(reports.error());
    std::size_t added = 0;
    for (const HidInputReport& r : **reports) {
      const auto reading = parseHidReport(r.bytes, in_.layout);
      if (!reading || !reading->pressed) continue;
      if (auto ev = debouncer_.onRawEdge(r.timestamp, *reading->pressed)) out.push_back(*ev), ++added;
    }
    if (auto ev = debouncer_.settle(monotonicNowNs())) out.push_back(*ev), ++added;
    return added;
  }

 private:
  HidReports in_;
  TimestampNs debounceNs_;
  SwitchDebouncer debouncer_;
};

class HidKnob final : public Encoder {
 public:
  HidKnob(std::string name, std::shared_ptr<HidReportPump> pump, HidReportLayout layout, int cpr)
      : in_(std::move(name), std::move(pump), layout), cpr_(cpr), counter_(cpr) {}
  DeviceState state() const override { return in_.life.state(); }
  Status start() override { return in_.life.toRunning(); }
  Status stop() override { return in_.life.toStopped(); }
  std::string describe() const override {
    return "HID knob (dial byte " + std::to_string(in_.layout.dialByte) + ", " + std::to_string(cpr_) + " counts/rev) on " +
           in_.pump->describe();
  }
  EncoderInfo info() const override { return {cpr_}; }
  std::int64_t count() const override { return counter_.count(); }
  Result<std::size_t> poll(std::vector<EncoderEvent>& out) override {
    auto reports = in_.poll();
    if (!reports) return std::unexpected(reports.error());
    std::size_t added = 0;
    for (const HidInputReport& r : **reports) {
      const auto reading = parseHidReport(r.bytes, in_.layout);
      if (!reading || reading->dialDelta == 0) continue;
      out.push_back(counter_.step(r.timestamp, reading->dialDelta));
      ++added;
    }
    return added;
  }

 private:
  HidReports in_;
  int cpr_;
  EncoderCounter counter_;
};

// A USB id, always hexadecimal as lsusb prints it: 077d, 0x077d or "077d".
Result<std::uint16_t> usbId(const ParamNode& p, std::string_view key) {
  auto node = p.at(key);
  if (!node) return std::unexpected(node.error());
  std::string text = (*node)->scalarText();
  if (text.rfind("0x", 0) == 0 || text.rfind("0X", 0) == 0) text = text.substr(2);
  unsigned v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 16);
  if (ec != std::errc() || end != text.data() + text.size() || v > 0xffff)
    return (*node)->error("expected a USB id, e.g. 0x077d");
  return static_cast<std::uint16_t>(v);
}

Result<HidSpec> spec(const ParamNode& p) {
  HidSpec s;
  auto vid = usbId(p, "vid");
  if (!vid) return std::unexpected(vid.error());
  auto pid = usbId(p, "pid");
  if (!pid) return std::unexpected(pid.error());
  auto serial = p.getOr<std::string>("serial", "");
  auto page = p.getOr<int>("usage_page", -1);
  auto usage = p.getOr<int>("usage", -1);
  for (const Error* e : {serial ? nullptr : &serial.error(), page ? nullptr : &page.error(), usage ? nullptr : &usage.error()})
    if (e) return std::unexpected(*e);
  s.vendorId = *vid, s.productId = *pid, s.serial = *serial, s.usagePage = *page, s.usage = *usage;
  return s;
}

Result<HidReportLayout> layout(const ParamNode& p, bool wantSwitch) {
  HidReportLayout l;
  auto node = p.at("report");
  if (!node) return std::unexpected(node.error());
  const ParamNode& r = **node;
  if (auto s = r.checkKeys({"id", "switch_byte", "switch_bit", "dial_byte"}); !s) return std::unexpected(s.error());
  auto id = r.getOr<int>("id", -1);
  auto sb = r.getOr<int>("switch_byte", -1);
  auto bit = r.getOr<int>("switch_bit", 0);
  auto db = r.getOr<int>("dial_byte", -1);
  for (const Error* e : {id ? nullptr : &id.error(), sb ? nullptr : &sb.error(), bit ? nullptr : &bit.error(), db ? nullptr : &db.error()})
    if (e) return std::unexpected(*e);
  if (*bit < 0 || *bit > 7) return r.at("switch_bit").value()->error("must be 0..7");
  if (wantSwitch && *sb < 0) return r.error("a HID switch needs report.switch_byte");
  if (!wantSwitch && *db < 0) return r.error("a HID knob needs report.dial_byte");
  if (*sb > 63 || *db > 63) return r.error("report bytes must be < 64");
  l.reportId = *id, l.switchByte = *sb, l.switchBit = *bit, l.dialByte = *db;
  l.minLength = std::max(wantSwitch ? *sb : *db, 0) + 1;
  return l;
}

Result<std::shared_ptr<HidReportPump>> sharedPump(const DeviceRequest& req, const HidSpec& s, const HidOpener& opener) {
  const std::string key = "hidapi." + std::to_string(s.vendorId) + ":" + std::to_string(s.productId) + ":" + s.serial;
  return req.context.shared<HidReportPump>(key, [&]() -> Result<std::shared_ptr<HidReportPump>> {
    auto source = opener(s);
    if (!source) return withContext(source.error(), req.params.where() + ": ");
    return std::make_shared<HidReportPump>(std::move(*source));
  });
}

// What the switch and the knob share: the same keys but one (`extraKey`), the device
// spec, the report layout, and the one report pump per physical device.
struct OpenedReport {
  std::shared_ptr<HidReportPump> pump;
  HidReportLayout layout;
};

Result<OpenedReport> openReport(const DeviceRequest& req, const HidOpener& opener, bool wantSwitch,
                                std::string_view extraKey) {
  const ParamNode& p = req.params;
  if (auto s = p.checkKeys({"backend", "required", "vid", "pid", "serial", "usage_page", "usage", "report", extraKey}); !s)
    return std::unexpected(s.error());
  auto sp = spec(p);
  if (!sp) return std::unexpected(sp.error());
  auto l = layout(p, wantSwitch);
  if (!l) return std::unexpected(l.error());
  auto pump = sharedPump(req, *sp, opener);
  if (!pump) return std::unexpected(pump.error());
  return OpenedReport{*pump, *l};
}

}  // namespace

void registerHidapiDevices(DeviceRegistry& registry, HidOpener opener) {
  registry.add<Switch>("hidapi", [opener](const DeviceRequest& req) -> Result<std::unique_ptr<Switch>> {
    auto opened = openReport(req, opener, true, "debounce_ms");
    if (!opened) return std::unexpected(opened.error());
    auto debounce = req.params.getOr<double>("debounce_ms", 5.0);
    if (!debounce) return std::unexpected(debounce.error());
    return std::make_unique<HidSwitch>(req.name, opened->pump, opened->layout, static_cast<TimestampNs>(*debounce * 1e6));
  });
  registry.add<Encoder>("hidapi", [opener](const DeviceRequest& req) -> Result<std::unique_ptr<Encoder>> {
    auto opened = openReport(req, opener, false, "counts_per_revolution");
    if (!opened) return std::unexpected(opened.error());
    const ParamNode& p = req.params;
    // No HID knob has a count to assume: a knob's own figure is required (96 was the
    // PowerMate's, wrongly - powermate.c says about 94 - and it is not a HID device).
    auto cpr = p.get<int>("counts_per_revolution");
    if (!cpr) return std::unexpected(cpr.error());
    if (*cpr <= 0) return p.at("counts_per_revolution").value()->error("must be > 0");
    return std::make_unique<HidKnob>(req.name, opened->pump, opened->layout, *cpr);
  });
}

}  // namespace imp::drivers
