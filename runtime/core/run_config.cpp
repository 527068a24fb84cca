#include "runtime/core/run_config.hpp"

#include <filesystem>

#include "runtime/core/config_files.hpp"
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

}  // namespace imp::config
