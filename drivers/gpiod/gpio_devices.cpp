#include "drivers/gpiod/gpio_devices.hpp"

#include <cmath>

#include "drivers/gpiod/gpio_edge_reader.hpp"
#include "drivers/gpiod/quadrature_decoder.hpp"
#include "hal/encoder_counter.hpp"
#include "hal/switch_debouncer.hpp"
#include "runtime/core/log.hpp"

namespace imp::drivers {
namespace {

// The running part both devices share: the reader thread starts and stops with the
// device, and poll() takes the edges it has merged.
class GpioRunning {
 public:
  GpioRunning(std::string name, std::unique_ptr<GpioLines> lines) : life_(std::move(name)), reader_(std::move(lines)) {}
  DeviceState state() const { return life_.state(); }
  Status start() {
    auto s = life_.toRunning();
    if (s) reader_.start();
    return s;
  }
  Status stop() {
    reader_.stop();
    return life_.toStopped();
  }
  // The edges since the last poll, oldest first (needs running).
  Status take(const char* operation, std::vector<GpioEdge>& edges) {
    if (auto s = life_.require(DeviceState::Running, operation); !s) return s;
    edges.clear();
    return reader_.take(edges);
  }
  std::string describeLines() const {
    std::string s = reader_.lines().describe();
    if (const auto n = reader_.queueOverflows(); n > 0) s.append(", ").append(std::to_string(n)).append(" edges not queued");
    return s;
  }

 private:
  Lifecycle life_;
  GpioEdgeReader reader_;
};

class GpioSwitch final : public Switch {
 public:
  GpioSwitch(std::string name, std::unique_ptr<GpioLines> lines, TimestampNs debounceNs)
      : run_(std::move(name), std::move(lines)), debounceNs_(debounceNs), debouncer_(debounceNs) {}
  ~GpioSwitch() override { (void)run_.stop(); }
  DeviceState state() const override { return run_.state(); }
  Status start() override { return run_.start(); }
  Status stop() override { return run_.stop(); }
  std::string describe() const override {
    return "GPIO switch on " + run_.describeLines() + ", debounce " + std::to_string(debounceNs_ / 1'000'000) + " ms";
  }
  SwitchInfo info() const override { return {debounceNs_}; }
  bool pressed() const override { return debouncer_.pressed(); }
  std::optional<std::uint64_t> ignoredEdges() const override { return debouncer_.ignoredEdges(); }

  Result<std::size_t> poll(std::vector<SwitchEvent>& out) override {
    if (auto s = run_.take("poll", edges_); !s) return std::unexpected(s.error());
    std::size_t added = 0;
    for (const GpioEdge& e : edges_)
      if (auto ev = debouncer_.onRawEdge(e.timestamp, e.high)) out.push_back(*ev), ++added;
    if (auto ev = debouncer_.settle(monotonicNowNs())) out.push_back(*ev), ++added;
    return added;
  }

 private:
  GpioRunning run_;
  TimestampNs debounceNs_;
  SwitchDebouncer debouncer_;
  std::vector<GpioEdge> edges_;
};

class GpioEncoder final : public Encoder {
 public:
  GpioEncoder(std::string name, std::unique_ptr<GpioLines> lines, int countsPerRevolution, int transitionsPerCount,
              int initialState)
      : run_(std::move(name), std::move(lines)), cpr_(countsPerRevolution), edges_(transitionsPerCount, initialState),
        counter_(countsPerRevolution) {}
  ~GpioEncoder() override { (void)run_.stop(); }
  DeviceState state() const override { return run_.state(); }
  Status start() override { return run_.start(); }
  Status stop() override { return run_.stop(); }
  std::string describe() const override {
    return "GPIO quadrature encoder on " + run_.describeLines() + ", " + std::to_string(cpr_) + " counts/rev, " +
           std::to_string(edges_.lostEdges()) + " edges lost";
  }
  EncoderInfo info() const override { return {cpr_}; }
  std::int64_t count() const override { return counter_.count(); }

  Result<std::size_t> poll(std::vector<EncoderEvent>& out) override {
    if (auto s = run_.take("poll", read_); !s) return std::unexpected(s.error());
    const std::uint64_t lostBefore = edges_.lostEdges();
    std::size_t added = 0;
    for (const GpioEdge& e : read_) {
      const int delta = edges_.onEdge(e);
      if (delta == 0) continue;
      out.push_back(counter_.step(e.timestamp, delta));
      ++added;
    }
    if (edges_.lostEdges() != lostBefore)
      log::get("gpiod")->warn("{}: {} edges lost so far (a line repeated its level)", run_.describeLines(),
                              edges_.lostEdges());
    return added;
  }

 private:
  GpioRunning run_;
  int cpr_;
  QuadratureEdges edges_;
  EncoderCounter counter_;
  std::vector<GpioEdge> read_;
};

Result<GpioRequest> baseRequest(const ParamNode& p) {
  GpioRequest r;
  auto chip = p.get<std::string>("chip");
  if (!chip) return std::unexpected(chip.error());
  auto activeLow = p.getOr<bool>("active_low", false);
  if (!activeLow) return std::unexpected(activeLow.error());
  auto bias = p.getOr<std::string>("bias", "none");
  if (!bias) return std::unexpected(bias.error());
  if (*bias != "none" && *bias != "pull-up") return p.at("bias").value()->error("expected 'none' or 'pull-up'");
  r.chip = *chip;
  r.activeLow = *activeLow;
  r.pullUp = *bias == "pull-up";
  return r;
}

Result<unsigned> lineOffset(const ParamNode& n) {
  auto v = n.as<int>();
  if (!v) return std::unexpected(v.error());
  if (*v < 0) return n.error("a line offset must be >= 0");
  return static_cast<unsigned>(*v);
}

}  // namespace

void registerGpiodDevices(DeviceRegistry& registry, GpioOpener opener) {
  registry.add<Switch>("gpiod", [opener](const DeviceRequest& req) -> Result<std::unique_ptr<Switch>> {
    const ParamNode& p = req.params;
    if (auto s = p.checkKeys({"backend", "required", "chip", "line", "active_low", "bias", "debounce_ms"}); !s)
      return std::unexpected(s.error());
    auto r = baseRequest(p);
    if (!r) return std::unexpected(r.error());
    auto lineNode = p.at("line");
    if (!lineNode) return std::unexpected(lineNode.error());
    auto line = lineOffset(**lineNode);
    if (!line) return std::unexpected(line.error());
    auto debounce = p.getOr<double>("debounce_ms", 5.0);
    if (!debounce) return std::unexpected(debounce.error());
    if (*debounce < 0 || *debounce > 1000) return p.at("debounce_ms").value()->error("must be 0..1000");
    r->offsets = {*line};
    auto lines = opener(*r);
    if (!lines) return withContext(lines.error(), p.where() + ": ");
    return std::make_unique<GpioSwitch>(req.name, std::move(*lines), static_cast<TimestampNs>(*debounce * 1e6));
  });
  registry.add<Encoder>("gpiod", [opener](const DeviceRequest& req) -> Result<std::unique_ptr<Encoder>> {
    const ParamNode& p = req.params;
    if (auto s = p.checkKeys({"backend", "required", "chip", "lines", "active_low", "bias", "counts_per_revolution",
                              "transitions_per_count"});
        !s)
      return std::unexpected(s.error());
    auto r = baseRequest(p);
    if (!r) return std::unexpected(r.error());
    auto lines = p.at("lines");
    if (!lines) return std::unexpected(lines.error());
    if (!(*lines)->isList() || (*lines)->size() != 2) return (*lines)->error("expected two line offsets [A, B]");
    for (const ParamNode& n : (*lines)->items()) {
      auto o = lineOffset(n);
      if (!o) return std::unexpected(o.error());
      r->offsets.push_back(*o);
    }
    auto cpr = p.getOr<int>("counts_per_revolution", 24);
    auto tpc = p.getOr<int>("transitions_per_count", 4);
    if (!cpr) return std::unexpected(cpr.error());
    if (!tpc) return std::unexpected(tpc.error());
    if (*cpr <= 0) return p.at("counts_per_revolution").value()->error("must be > 0");
    if (*tpc < 1 || *tpc > 4) return p.at("transitions_per_count").value()->error("must be 1..4");
    auto opened = opener(*r);
    if (!opened) return withContext(opened.error(), p.where() + ": ");
    auto levels = (*opened)->levels();
    if (!levels) return withContext(levels.error(), p.where() + ": ");
    const int initial = ((*levels)[0] ? 2 : 0) | ((*levels)[1] ? 1 : 0);
    return std::make_unique<GpioEncoder>(req.name, std::move(*opened), *cpr, *tpc, initial);
  });
}

}  // namespace imp::drivers
