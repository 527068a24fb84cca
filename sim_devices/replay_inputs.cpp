#include "sim_devices/replay_inputs.hpp"


#include <filesystem>
#include <fstream>
#include <optional>

#include "hal/lifecycle.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/core/csv_file.hpp"

namespace imp::sim {
namespace {

constexpr const char* kHeader = "frame,device,timestamp_ns,pressed,delta,count,angle_rad,sequence";

std::optional<RecordedInput> parseLine(const std::vector<std::string>& f) {
  if (f.size() != 8 || (f[1] != "switch" && f[1] != "encoder")) return std::nullopt;
  RecordedInput r;
  r.isSwitch = f[1] == "switch";
  int pressed = 0;
  TimestampNs t = 0;
  std::uint64_t seq = 0;
  if (!parseCsvField(f[0], r.frame) || !parseCsvField(f[2], t) || !parseCsvField(f[3], pressed) ||
      !parseCsvField(f[4], r.turn.delta) || !parseCsvField(f[5], r.turn.count) || !parseCsvField(f[6], r.turn.angleRad) ||
      !parseCsvField(f[7], seq))
    return std::nullopt;
  r.press = {t, pressed != 0, seq};
  r.turn.timestamp = t;
  r.turn.sequence = seq;
  return r;
}

// What both replay inputs share: the events of one device kind and the frame cursor.
class InputTape {
 public:
  InputTape(std::vector<RecordedInput> events, std::shared_ptr<ReplayCursor> cursor)
      : events_(std::move(events)), cursor_(std::move(cursor)) {}
  // Calls `take` for each event due by the cursor's frame; returns how many.
  template <class Take>
  std::size_t due(Take take) {
    if (!cursor_->started) return 0;
    const std::uint64_t frame = cursor_->frame;
    std::size_t n = 0;
    for (; next_ < events_.size() && events_[next_].frame <= frame; ++next_, ++n) take(events_[next_]);
    return n;
  }
  std::size_t size() const { return events_.size(); }

 private:
  std::vector<RecordedInput> events_;
  std::shared_ptr<ReplayCursor> cursor_;
  std::size_t next_ = 0;
};

class ReplaySwitch final : public Switch {
 public:
  ReplaySwitch(std::string name, std::string dir, InputTape tape) : life_(std::move(name)), dir_(std::move(dir)), tape_(std::move(tape)) {}
  DeviceState state() const override { return life_.state(); }
  Status start() override { return life_.toRunning(); }
  Status stop() override { return life_.toStopped(); }
  std::string describe() const override { return "replay of " + dir_ + ": " + std::to_string(tape_.size()) + " switch events"; }
  SwitchInfo info() const override { return {}; }
  bool pressed() const override { return pressed_; }
  Result<std::size_t> poll(std::vector<SwitchEvent>& out) override {
    if (auto s = life_.require(DeviceState::Running, "poll"); !s) return std::unexpected(s.error());
    return tape_.due([&](const RecordedInput& r) {
      out.push_back(r.press);
      pressed_ = r.press.pressed;
    });
  }

 private:
  Lifecycle life_;
  std::string dir_;
  InputTape tape_;
  bool pressed_ = false;
};

class ReplayEncoder final : public Encoder {
 public:
  ReplayEncoder(std::string name, std::string dir, InputTape tape, int countsPerRevolution)
      : life_(std::move(name)), dir_(std::move(dir)), tape_(std::move(tape)), counts_(countsPerRevolution) {}
  DeviceState state() const override { return life_.state(); }
  Status start() override { return life_.toRunning(); }
  Status stop() override { return life_.toStopped(); }
  std::string describe() const override { return "replay of " + dir_ + ": " + std::to_string(tape_.size()) + " encoder events"; }
  EncoderInfo info() const override { return {counts_}; }
  std::int64_t count() const override { return count_; }
  Result<std::size_t> poll(std::vector<EncoderEvent>& out) override {
    if (auto s = life_.require(DeviceState::Running, "poll"); !s) return std::unexpected(s.error());
    return tape_.due([&](const RecordedInput& r) {
      out.push_back(r.turn);
      count_ = r.turn.count;
    });
  }

 private:
  Lifecycle life_;
  std::string dir_;
  InputTape tape_;
  int counts_;
  std::int64_t count_ = 0;
};

struct ReplaySource {
  std::string dir;
  std::vector<RecordedInput> events;
  std::shared_ptr<ReplayCursor> cursor;
};

Result<ReplaySource> openSource(const DeviceRequest& request, std::initializer_list<std::string_view> keys, bool wantSwitch) {
  const ParamNode& p = request.params;
  if (auto s = p.checkKeys(keys); !s) return std::unexpected(s.error());
  auto dir = p.get<std::string>("dir");
  if (!dir) return std::unexpected(dir.error());
  const std::string resolved = config::resolveRelative(p.file(), *dir);
  auto all = readRecordedInputs(resolved);
  if (!all) return withContext(all.error(), p.at("dir").value()->where() + ": ");
  auto cursor = sharedReplayCursor(request);
  if (!cursor) return std::unexpected(cursor.error());
  ReplaySource src{resolved, {}, std::move(*cursor)};
  for (RecordedInput& r : *all)
    if (r.isSwitch == wantSwitch) src.events.push_back(std::move(r));
  return src;
}

}  // namespace

Result<std::vector<RecordedInput>> readRecordedInputs(const std::string& dir) {
  const std::string path = dir + "/inputs.csv";
  std::vector<RecordedInput> events;
  if (!std::filesystem::exists(path)) return events;
  std::ifstream in(path);
  auto rows = readCsvRows(in, path, kHeader);
  if (!rows) return std::unexpected(rows.error());
  for (const CsvRow& row : *rows) {
    auto r = parseLine(row.fields);
    // A run killed mid-line leaves a torn last line: what came before is still good.
    if (!r && row.last) break;
    if (!r) return fail(ErrorCode::InvalidArgument, path + ":" + std::to_string(row.line) +
                                                        ": expected frame,switch|encoder,6 numbers");
    if (!events.empty() && r->frame < events.back().frame)
      return fail(ErrorCode::InvalidArgument, path + ":" + std::to_string(row.line) + ": frames go backwards");
    events.push_back(*r);
  }
  return events;
}

Result<std::unique_ptr<Switch>> makeReplaySwitch(const DeviceRequest& request) {
  auto src = openSource(request, {"backend", "required", "dir", "debounce_ms"}, true);
  if (!src) return std::unexpected(src.error());
  return std::make_unique<ReplaySwitch>(request.name, src->dir, InputTape(std::move(src->events), src->cursor));
}

Result<std::unique_ptr<Encoder>> makeReplayEncoder(const DeviceRequest& request) {
  auto src = openSource(request, {"backend", "required", "dir", "counts_per_revolution"}, false);
  if (!src) return std::unexpected(src.error());
  auto counts = request.params.getOr<int>("counts_per_revolution", 96);
  if (!counts) return std::unexpected(counts.error());
  if (*counts < 1) return request.params.at("counts_per_revolution").value()->error("must be >= 1");
  return std::make_unique<ReplayEncoder>(request.name, src->dir, InputTape(std::move(src->events), src->cursor), *counts);
}

}  // namespace imp::sim
