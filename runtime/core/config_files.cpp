#include "runtime/core/config_files.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "runtime/core/embedded_files.hpp"

namespace imp::config {
namespace {

bool isEmbedded(const std::string& path) { return path.rfind(kEmbeddedPrefix, 0) == 0; }

}  // namespace

Result<std::string> readTextFile(const std::string& path) {
  if (isEmbedded(path)) {
    const std::string key = path.substr(std::string(kEmbeddedPrefix).size());
    for (const auto& file : embeddedConfig())
      if (file.path == key) return std::string(file.text);
    return fail(ErrorCode::NotFound, path + ": no such embedded config file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::NotFound, path + ": cannot open (" +
                                                (std::filesystem::exists(path) ? "permission denied"
                                                                               : "no such file") +
                                                ")");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return fail(ErrorCode::Io, path + ": read error");
  return text.str();
}

std::string resolveRelative(const std::string& base, const std::string& relative) {
  std::filesystem::path rel(relative);
  if (rel.is_absolute() || isEmbedded(relative)) return relative;
  if (isEmbedded(base)) {
    std::filesystem::path b(base.substr(std::string(kEmbeddedPrefix).size()));
    return kEmbeddedPrefix + (b.parent_path() / rel).lexically_normal().generic_string();
  }
  return (std::filesystem::path(base).parent_path() / rel).lexically_normal().generic_string();
}

std::vector<std::string> embeddedFiles() {
  std::vector<std::string> paths;
  for (const auto& file : embeddedConfig()) paths.emplace_back(file.path);
  return paths;
}

}  // namespace imp::config
