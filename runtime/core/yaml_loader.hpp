#pragma once
// YAML -> ParamNode, with `!include path` (relative to the including file) so that a
// run config can be made of separate rig, prototype and scenario files.
#include <string>

#include "hal/param_tree.hpp"

namespace imp::config {

Result<ParamNode> loadYaml(const std::string& path);
Result<ParamNode> parseYaml(const std::string& text, const std::string& fileLabel);

}  // namespace imp::config
