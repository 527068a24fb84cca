#include "runtime/core/log.hpp"

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/stdout_sinks.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>

namespace imp::log {
namespace {

struct Registry {
  std::mutex mutex;
  spdlog::sink_ptr sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  spdlog::level::level_enum defaultLevel = spdlog::level::info;
  std::map<std::string, spdlog::level::level_enum, std::less<>> moduleLevels;
  std::map<std::string, std::shared_ptr<spdlog::logger>, std::less<>> loggers;
};

Registry& registry() {
  static Registry r;
  return r;
}

std::optional<spdlog::level::level_enum> parseLevel(std::string_view text) {
  const auto level = spdlog::level::from_str(std::string(text));
  if (level == spdlog::level::off && text != "off") return std::nullopt;
  return level;
}

spdlog::level::level_enum levelFor(const Registry& r, const std::string& module) {
  auto it = r.moduleLevels.find(module);
  return it == r.moduleLevels.end() ? r.defaultLevel : it->second;
}

// syslog priorities for spdlog's levels: trace, debug -> 7, info -> 6, warn -> 4, error -> 3, critical -> 2.
class JournaldPriority final : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&, spdlog::memory_buf_t& dest) override {
    static constexpr std::string_view kPrefix[] = {"<7>", "<7>", "<6>", "<4>", "<3>", "<2>", ""};
    const std::string_view p = kPrefix[static_cast<int>(msg.level)];
    dest.append(p.data(), p.data() + p.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override { return std::make_unique<JournaldPriority>(); }
};

}  // namespace

void useJournaldFormat() {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  r.sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();  // no colour codes in the journal
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  formatter->add_flag<JournaldPriority>('*').set_pattern("%*[%n] %v");
  r.sink->set_formatter(std::move(formatter));
  for (auto& [name, logger] : r.loggers) logger->sinks() = {r.sink};
}

std::shared_ptr<spdlog::logger> get(const std::string& module) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  auto it = r.loggers.find(module);
  if (it != r.loggers.end()) return it->second;
  auto logger = std::make_shared<spdlog::logger>(module, r.sink);
  logger->set_level(levelFor(r, module));
  r.loggers.emplace(module, logger);
  return logger;
}

bool configure(std::string_view spec) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  bool ok = true;
  while (!spec.empty()) {
    const auto comma = spec.find(',');
    std::string_view item = spec.substr(0, comma);
    spec = comma == std::string_view::npos ? std::string_view{} : spec.substr(comma + 1);
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const auto level = parseLevel(eq == std::string_view::npos ? item : item.substr(eq + 1));
    if (!level) {
      ok = false;
      continue;
    }
    if (eq == std::string_view::npos)
      r.defaultLevel = *level;
    else
      r.moduleLevels[std::string(item.substr(0, eq))] = *level;
  }
  for (auto& [name, logger] : r.loggers) logger->set_level(levelFor(r, name));
  return ok;
}

void configureFromEnvironment() {
  if (const char* spec = std::getenv("IMP_LOG")) {
    if (!configure(spec)) get("log")->warn("IMP_LOG='{}' has an unknown level; ignored it", spec);
  }
}

}  // namespace imp::log
