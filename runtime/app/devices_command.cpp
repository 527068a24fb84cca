// `imp devices`: opens each configured device and reports it.
#include <cstdio>

#include "runtime/app/command.hpp"
#include "runtime/app/rig_builder.hpp"
#include "runtime/config/config_files.hpp"

namespace imp::app {
namespace {

int devicesCommand(const std::string& configPath) {
  auto config = loadConfig(configPath);
  if (!config) return reportError(config.error(), kExitUsage);
  DeviceRegistry registry;
  app::registerBackends(registry);
  const auto reports = app::probeDevices(*config, registry, "out");
  bool requiredFailed = false, configFailed = false;
  for (const auto& r : reports) {
    std::printf("%-20s %-8s %-7s %s\n", r.key.c_str(), r.backend.c_str(), r.opened ? "opened" : "FAILED",
                r.detail.c_str());
    requiredFailed = requiredFailed || (!r.opened && r.required);
    configFailed = configFailed || r.configError;
  }
  if (configFailed) return kExitUsage;
  return requiredFailed ? kExitFailure : kExitOk;
}

}  // namespace

Command addDevicesCommand(CLI::App& app) {
  auto config = std::make_shared<std::string>(config::kDefaultConfig);
  CLI::App* devices = app.add_subcommand("devices", "Open each configured device and report it");
  devices->add_option("--config", *config, "Run config YAML")->capture_default_str();
  return {devices, [config] { return devicesCommand(*config); }};
}

}  // namespace imp::app
