#pragma once
// One spdlog logger per module, levels from IMP_LOG ("info", "tracking=debug,sim=warn").
// In daemon mode lines go to stderr with journald priority prefixes ("<3>" error ...).
#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <string_view>

namespace imp::log {

std::shared_ptr<spdlog::logger> get(const std::string& module);

// Applies a level spec like "info" or "tracking=debug,sim=warn"; returns false on a bad spec.
bool configure(std::string_view spec);
// Reads IMP_LOG from the environment (and keeps what configure() set otherwise).
void configureFromEnvironment();
// Daemon mode: plain lines on stderr, each with its journald priority ("<3>" error ...).
void useJournaldFormat();

}  // namespace imp::log
