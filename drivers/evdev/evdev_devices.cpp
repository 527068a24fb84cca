#include "drivers/evdev/evdev_devices.hpp"

#include <linux/input-event-codes.h>

#include <charconv>

#include "drivers/evdev/evdev_frames.hpp"
#include "hal/encoder_counter.hpp"
#include "hal/switch_debouncer.hpp"
#include "runtime/core/log.hpp"

namespace imp::drivers {
namespace {

// Reads the device's frames once and hands each reader (the switch, the knob) its copy:
// with `grab` only one fd gets the events, so the two must share it.
class EvdevPump {
 public:
  explicit EvdevPump(std::unique_ptr<EvdevSource> source) : source_(std::move(source)) {}
  int subscribe() {
    queues_.emplace_back();
    return static_cast<int>(queues_.size()) - 1;
  }
  Status take(int reader, std::vector<EvdevFrame>& out) {
    incoming_.clear();
    const std::uint64_t dropsBefore = frames_.drops();
    Status s = frames_.read(*source_, incoming_);
    if (frames_.drops() != dropsBefore)
      log::get("evdev")->warn("{}: the kernel's event buffer overflowed (SYN_DROPPED, {} so far): the dial's counts "
                              "in it are lost, the button resynced",
                              source_->describe(), frames_.drops());
    for (auto& q : queues_) q.insert(q.end(), incoming_.begin(), incoming_.end());
    auto& mine = queues_[static_cast<std::size_t>(reader)];
    out.clear();
    out.swap(mine);
    return s;
  }
  std::string describe() const {
    return source_->describe() + ", " + std::to_string(frames_.drops()) + " SYN_DROPPED";
  }

 private:
  std::unique_ptr<EvdevSource> source_;
  EvdevFrameReader frames_;
  std::vector<std::vector<EvdevFrame>> queues_;
  std::vector<EvdevFrame> incoming_;
};

// What the switch and the knob share: the lifecycle, the shared reader, their code.
class EvdevInput {
 public:
  EvdevInput(std::string name, std::shared_ptr<EvdevPump> pump, std::uint16_t code)
      : life_(std::move(name)), pump_(std::move(pump)), reader_(pump_->subscribe()), code_(code) {}
  DeviceState state() const { return life_.state(); }
  Status start() { return life_.toRunning(); }
  Status stop() { return life_.toStopped(); }
  Status requireRunning() const { return life_.require(DeviceState::Running, "poll"); }
  // The frames since the last take into frames(); the read's error, if any, comes after
  // them, so what arrived before an unplug still counts.
  Status take() { return pump_->take(reader_, frames_); }
  const std::vector<EvdevFrame>& frames() const { return frames_; }
  std::uint16_t code() const { return code_; }
  std::string source() const { return pump_->describe(); }

 private:
  Lifecycle life_;
  std::shared_ptr<EvdevPump> pump_;
  int reader_;
  std::uint16_t code_;
  std::vector<EvdevFrame> frames_;
};

class EvdevSwitch final : public Switch {
 public:
  EvdevSwitch(std::string name, std::shared_ptr<EvdevPump> pump, std::uint16_t code, TimestampNs debounceNs)
      : in_(std::move(name), std::move(pump), code), debounceNs_(debounceNs), debouncer_(debounceNs) {}
  DeviceState state() const override { return in_.state(); }
  Status start() override { return in_.start(); }
  Status stop() override { return in_.stop(); }
  std::string describe() const override {
    return "evdev switch (key " + std::to_string(in_.code()) + ") on " + in_.source() + ", debounce " +
           std::to_string(debounceNs_ / 1'000'000) + " ms";
  }
  SwitchInfo info() const override { return {debounceNs_}; }
  bool pressed() const override { return debouncer_.pressed(); }
  std::optional<std::uint64_t> ignoredEdges() const override { return debouncer_.ignoredEdges(); }
  Result<std::size_t> poll(std::vector<SwitchEvent>& out) override {
    if (auto s = in_.requireRunning(); !s) return std::unexpected(s.error());
    Status read = in_.take();
    std::size_t added = 0;
    for (const EvdevFrame& f : in_.frames())
      if (const auto level = keyLevel(f, in_.code()))
        if (auto ev = debouncer_.onRawEdge(f.timestamp, *level)) out.push_back(*ev), ++added;
    if (!read) return std::unexpected(read.error());
    if (auto ev = debouncer_.settle(monotonicNowNs())) out.push_back(*ev), ++added;
    return added;
  }

 private:
  EvdevInput in_;
  TimestampNs debounceNs_;
  SwitchDebouncer debouncer_;
};

class EvdevKnob final : public Encoder {
 public:
  EvdevKnob(std::string name, std::shared_ptr<EvdevPump> pump, std::uint16_t code, int cpr)
      : in_(std::move(name), std::move(pump), code), cpr_(cpr), counter_(cpr) {}
  DeviceState state() const override { return in_.state(); }
  Status start() override { return in_.start(); }
  Status stop() override { return in_.stop(); }
  std::string describe() const override {
    return "evdev knob (relative axis " + std::to_string(in_.code()) + ", " + std::to_string(cpr_) +
           " counts/rev) on " + in_.source();
  }
  EncoderInfo info() const override { return {cpr_}; }
  std::int64_t count() const override { return counter_.count(); }
  Result<std::size_t> poll(std::vector<EncoderEvent>& out) override {
    if (auto s = in_.requireRunning(); !s) return std::unexpected(s.error());
    Status read = in_.take();
    std::size_t added = 0;
    for (const EvdevFrame& f : in_.frames())
      if (const std::int32_t delta = relativeSum(f, in_.code()); delta != 0)
        out.push_back(counter_.step(f.timestamp, delta)), ++added;
    if (!read) return std::unexpected(read.error());
    return added;
  }

 private:
  EvdevInput in_;
  int cpr_;
  EncoderCounter counter_;
};

// A USB id as lsusb prints it (077d), with or without 0x; -1 when the key is absent.
Result<int> optionalUsbId(const ParamNode& p, std::string_view key) {
  const ParamNode* n = p.find(key);
  if (n == nullptr || n->isNull()) return -1;
  std::string_view text = n->scalarText();
  if (text.starts_with("0x") || text.starts_with("0X")) text.remove_prefix(2);
  int v = -1;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v, 16);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || v < 0 || v > 0xffff)
    return n->error("expected a USB id, e.g. 077d");
  return v;
}

Result<EvdevSpec> deviceSpec(const ParamNode& p) {
  EvdevSpec s;
  auto path = p.getOr<std::string>("device", "");
  auto name = p.getOr<std::string>("name", "");
  auto vid = optionalUsbId(p, "vid");
  auto pid = optionalUsbId(p, "pid");
  auto grab = p.getOr<bool>("grab", false);
  for (const Error* e : {path ? nullptr : &path.error(), name ? nullptr : &name.error(), vid ? nullptr : &vid.error(),
                         pid ? nullptr : &pid.error(), grab ? nullptr : &grab.error()})
    if (e) return std::unexpected(*e);
  if (path->empty() && name->empty() && *vid < 0)
    return p.error("an evdev device needs `device` (a /dev/input/by-id/... path), `name` or `vid`/`pid`");
  if ((*vid < 0) != (*pid < 0)) return p.error("give both `vid` and `pid`, or neither");
  s.path = *path, s.name = *name, s.vendorId = *vid, s.productId = *pid, s.grab = *grab;
  return s;
}

// `key`'s event code: a name from linux/input-event-codes.h of `type`'s kind, or a number.
Result<std::uint16_t> eventCode(const ParamNode& p, std::string_view key, std::uint16_t type, std::uint16_t fallback) {
  const ParamNode* n = p.find(key);
  if (n == nullptr || n->isNull()) return fallback;
  if (auto number = n->as<int>(); number && *number >= 0 && *number <= 0x2ff) return static_cast<std::uint16_t>(*number);
  if (auto code = evdevCodeFromName(type, n->scalarText())) return *code;
  return n->error(std::string("unknown ") + (type == EV_KEY ? "key (e.g. BTN_0)" : "relative axis (e.g. REL_DIAL)") +
                  " '" + n->scalarText() + "'");
}

Result<std::shared_ptr<EvdevPump>> sharedPump(const DeviceRequest& req, const EvdevSpec& s, const EvdevOpener& opener) {
  return req.context.shared<EvdevPump>("evdev." + describeSpec(s), [&]() -> Result<std::shared_ptr<EvdevPump>> {
    auto source = opener(s);
    if (!source) return withContext(source.error(), req.params.where() + ": ");
    return std::make_shared<EvdevPump>(std::move(*source));
  });
}

Result<std::shared_ptr<EvdevPump>> openPump(const DeviceRequest& req, const EvdevOpener& opener,
                                            std::initializer_list<std::string_view> keys) {
  if (auto s = req.params.checkKeys(keys); !s) return std::unexpected(s.error());
  auto spec = deviceSpec(req.params);
  if (!spec) return std::unexpected(spec.error());
  return sharedPump(req, *spec, opener);
}

}  // namespace

void registerEvdevDevices(DeviceRegistry& registry, EvdevOpener opener) {
  registry.add<Switch>("evdev", [opener](const DeviceRequest& req) -> Result<std::unique_ptr<Switch>> {
    const ParamNode& p = req.params;
    auto code = eventCode(p, "key", EV_KEY, BTN_0);
    if (!code) return std::unexpected(code.error());
    auto debounce = p.getOr<double>("debounce_ms", 5.0);
    if (!debounce) return std::unexpected(debounce.error());
    if (*debounce < 0 || *debounce > 1000) return p.at("debounce_ms").value()->error("must be 0..1000");
    auto pump = openPump(req, opener, {"backend", "required", "device", "name", "vid", "pid", "grab", "key", "debounce_ms"});
    if (!pump) return std::unexpected(pump.error());
    return std::make_unique<EvdevSwitch>(req.name, *pump, *code, static_cast<TimestampNs>(*debounce * 1e6));
  });
  registry.add<Encoder>("evdev", [opener](const DeviceRequest& req) -> Result<std::unique_ptr<Encoder>> {
    const ParamNode& p = req.params;
    auto code = eventCode(p, "axis", EV_REL, REL_DIAL);
    if (!code) return std::unexpected(code.error());
    // powermate.c's header: "it measures approximately 94 \"clicks\" for one full rotation".
    auto cpr = p.getOr<int>("counts_per_revolution", 94);
    if (!cpr) return std::unexpected(cpr.error());
    if (*cpr <= 0) return p.at("counts_per_revolution").value()->error("must be > 0");
    auto pump = openPump(req, opener,
                         {"backend", "required", "device", "name", "vid", "pid", "grab", "axis", "counts_per_revolution"});
    if (!pump) return std::unexpected(pump.error());
    return std::make_unique<EvdevKnob>(req.name, *pump, *code, *cpr);
  });
}

}  // namespace imp::drivers
