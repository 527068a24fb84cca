#pragma once
// Generated at build time from config/ (see runtime/CMakeLists.txt).
#include <span>
#include <string_view>

namespace imp::config {

struct EmbeddedFile {
  std::string_view path;  // relative to config/
  std::string_view text;
};

std::span<const EmbeddedFile> embeddedConfig();

}  // namespace imp::config
