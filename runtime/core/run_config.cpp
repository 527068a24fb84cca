#include "runtime/core/run_config.hpp"

#include <filesystem>

#include "runtime/core/config_files.hpp"
#include "runtime/core/json.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp::config {

Result<ParamNode> loadRunConfig(const std::string& path) {
  if (path.rfind(kEmbeddedPrefix, 0) != 0 && !std::filesystem::exists(path))
    return fail(ErrorCode::NotFound, path + ": no such config file");
  return loadYaml(path);
}

void setPace(ParamNode& config, const std::string& pace) {
  ParamNode scenario = config.has("scenario") ? *config.find("scenario") : ParamNode::map("--pace", 0, "scenario");
  scenario.set("pace", ParamNode::scalar(pace, "--pace", 0, "scenario.pace"));
  config.set("scenario", scenario);
}

Status useNullDisplay(ParamNode& config) {
  auto rigNode = config.at("rig");
  if (!rigNode) return std::unexpected(rigNode.error());
  ParamNode rig = **rigNode;
  auto devicesNode = rig.at("devices");
  if (!devicesNode) return std::unexpected(devicesNode.error());
  ParamNode devices = **devicesNode;
  auto display = parseYaml("backend: null", "bench:devices.display");
  if (!display) return std::unexpected(display.error());
  devices.set("display", *display);
  rig.set("devices", devices);
  config.set("rig", rig);
  return {};
}

Status useRecordedDevices(ParamNode& config, const std::string& raw, bool realtime) {
  auto rigNode = config.at("rig");
  if (!rigNode) return std::unexpected(rigNode.error());
  ParamNode rig = **rigNode;
  int counts = 96;  // the knob's counts per revolution as recorded, so its angle comes back the same
  if (auto c = rig.atPath({"devices", "encoder", "counts_per_revolution"}); c)
    if (auto v = (*c)->as<int>(); v) counts = *v;
  const std::string dir = json::formatJson(json::Json(raw), json::Layout::Wire);
  const std::string yaml = "camera: {backend: replay, dir: " + dir + ", pace: " + (realtime ? "realtime" : "fast") +
                           "}\nswitch: {backend: replay, dir: " + dir + "}\nencoder: {backend: replay, dir: " + dir +
                           ", counts_per_revolution: " + std::to_string(counts) + "}\ndisplay: {backend: null}\n";
  auto devices = parseYaml(yaml, "imp replay:devices");
  if (!devices) return std::unexpected(devices.error());
  rig.set("devices", *devices);
  config.set("rig", rig);
  return {};
}

}  // namespace imp::config
