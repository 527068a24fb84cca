#include "runtime/app/command.hpp"

#include <cmath>
#include <cstdlib>

#include <filesystem>
#include <iostream>

#include "runtime/app/rig_builder.hpp"
#include "runtime/pipeline/rig_open.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/core/run_config.hpp"

namespace imp::app {

int reportError(const Error& e, int code) {
  std::cerr << "imp: " << e.message << "\n";
  return code;
}

CLI::Validator finiteWithin(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0') return "'" + text + "' is not a number";
        if (!std::isfinite(v) || v < lo || v > hi)
          return "'" + text + "' is not within [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]";
        return {};
      },
      "FINITE in [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]");
}

int exitCodeFor(const Error& e) { return pipeline::isConfigError(e) ? kExitUsage : kExitFailure; }

Result<ParamNode> loadConfig(const std::string& path) { return config::loadRunConfig(path); }

Command commandGroup(CLI::App* group, std::vector<Command> children) {
  group->require_subcommand(1);
  return {group, [children = std::move(children)] {
            for (const Command& child : children)
              if (child.parser->parsed()) return child.run();
            return kExitUsage;
          }};
}

void setPace(ParamNode& config, const std::string& pace) { config::setPace(config, pace); }

}  // namespace imp::app
