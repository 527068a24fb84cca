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
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return fail(ErrorCode::NotFound, path + ": no such file");
  // A directory, /dev/zero or a FIFO would be read forever: config is a regular file.
  if (!std::filesystem::is_regular_file(status))
    return fail(ErrorCode::InvalidArgument, path + ": not a regular file (a directory or a device?)");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxTextFileBytes)
    return fail(ErrorCode::InvalidArgument, path + ": " + std::to_string(size / 1024) + " KiB, over the " +
                                                std::to_string(kMaxTextFileBytes / 1024 / 1024) +
                                                " MiB a config file may have");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::NotFound, path + ": cannot open (permission denied)");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) return fail(ErrorCode::Io, path + ": read error");
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

std::string absolutePath(const std::string& path) {
  if (path.empty() || isEmbedded(path)) return path;
  return std::filesystem::absolute(path).lexically_normal().string();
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
