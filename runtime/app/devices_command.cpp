// `imp devices`: opens each configured device and reports it, then probes what is
// plugged in (video devices, HID devices, GPIO chips) so that a rig config can be
// filled in. Exit codes are the configured devices': 0 all opened, 2 a config error,
// 1 a required device failed. The probe only informs: `--probe-only` exits 0.
#include <cstdio>

#include "runtime/app/command.hpp"
#include "runtime/app/hardware_probe.hpp"
#include "runtime/app/rig_builder.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/config_files.hpp"

namespace imp::app {
namespace {

struct DevicesOptions {
  std::string config = config::kDefaultConfig;
  bool probeOnly = false;
  bool json = false;
};

json::Json reportJson(const DeviceReport& r) {
  return {{"key", r.key}, {"backend", r.backend}, {"opened", r.opened}, {"required", r.required}, {"detail", r.detail}};
}

int exitCodeOf(const std::vector<DeviceReport>& reports) {
  bool requiredFailed = false, configFailed = false;
  for (const auto& r : reports) {
    requiredFailed = requiredFailed || (!r.opened && r.required);
    configFailed = configFailed || r.configError;
  }
  if (configFailed) return kExitUsage;
  return requiredFailed ? kExitFailure : kExitOk;
}

int devicesCommand(const DevicesOptions& o) {
  std::vector<DeviceReport> reports;
  if (!o.probeOnly) {
    auto config = loadConfig(o.config);
    if (!config) return reportError(config.error(), kExitUsage);
    DeviceRegistry registry;
    app::registerBackends(registry);
    reports = app::probeDevices(*config, registry, "out");
  }
  const HardwareProbe probe = probeHardware();
  if (o.json) {
    json::Json configured = json::Json::array();
    for (const auto& r : reports) configured.push_back(reportJson(r));
    const json::Json all = {{"configured", std::move(configured)}, {"plugged_in", probeJson(probe)}};
    std::printf("%s\n", json::formatJson(all).c_str());
    return exitCodeOf(reports);
  }
  if (!o.probeOnly) std::printf("Configured (%s):\n", o.config.c_str());
  for (const auto& r : reports)
    std::printf("  %-20s %-8s %-7s %s\n", r.key.c_str(), r.backend.c_str(), r.opened ? "opened" : "FAILED", r.detail.c_str());
  std::printf("%sPlugged in:\n%s", o.probeOnly ? "" : "\n", probeText(probe).c_str());
  return exitCodeOf(reports);
}

CLI::App* devicesOptions(CLI::App& app, DevicesOptions& o) {
  CLI::App* devices = app.add_subcommand("devices", "Open each configured device and list what is plugged in");
  devices->add_option("--config", o.config, "Run config YAML")->capture_default_str();
  devices->add_flag("--probe-only", o.probeOnly, "Only list the plugged-in video, HID and GPIO devices");
  devices->add_flag("--json", o.json, "Machine-readable output");
  return devices;
}

}  // namespace

Command addDevicesCommand(CLI::App& app) { return addCommand<DevicesOptions>(app, devicesOptions, devicesCommand); }

}  // namespace imp::app
