#include "runtime/core/allowed_roots.hpp"

#include <unistd.h>

#include <cctype>
#include <filesystem>

#include "runtime/core/config_files.hpp"
#include "runtime/core/run_config.hpp"

namespace imp::config {
namespace {

namespace fs = std::filesystem;

Result<std::string> resolvedFolder(const std::string& path, const ParamNode& where) {
  std::error_code ec;
  const fs::path resolved = fs::canonical(path, ec);
  if (ec || !fs::is_directory(resolved, ec)) return where.error("'" + path + "' is not an existing folder");
  return resolved.string();
}

bool inside(const fs::path& path, const fs::path& root) {
  auto p = path.begin();
  for (auto r = root.begin(); r != root.end(); ++r, ++p)
    if (p == path.end() || *p != *r) return false;
  return true;
}

// "<path>:<line>[:<column>]" when `message` starts with it, else "<path>".
std::string locationIn(const std::string& message, const std::string& path) {
  if (message.rfind(path + ":", 0) != 0) return path;
  std::size_t end = path.size();
  for (int field = 0; field < 2 && end < message.size() && message[end] == ':'; ++field) {
    std::size_t digits = end + 1;
    while (digits < message.size() && std::isdigit(static_cast<unsigned char>(message[digits])) != 0) ++digits;
    if (digits == end + 1) break;
    end = digits;
  }
  return message.substr(0, end);
}

}  // namespace

Result<std::vector<std::string>> allowedRoots(const ParamNode& config, const std::string& configPath,
                                              const std::string& outDir) {
  std::vector<std::string> roots;
  const ParamNode* daemon = config.find("daemon");
  const ParamNode* list = daemon != nullptr ? daemon->find("allowed_roots") : nullptr;
  if (daemon != nullptr)
    if (auto s = daemon->checkKeys({"allowed_roots"}); !s) return std::unexpected(s.error());
  if (list == nullptr || list->isNull()) {
    std::error_code ec;
    if (configPath.rfind(kEmbeddedPrefix, 0) != 0)
      if (auto folder = fs::canonical(fs::absolute(configPath, ec).parent_path(), ec); !ec) roots.push_back(folder.string());
    fs::create_directories(outDir, ec);
    if (auto out = fs::canonical(outDir, ec); !ec) roots.push_back(out.string());
    return roots;
  }
  if (!list->isList()) return list->error("expected a list of folders");
  for (const ParamNode& item : list->items()) {
    auto text = item.as<std::string>();
    if (!text) return std::unexpected(text.error());
    auto folder = resolvedFolder(resolveRelative(item.file(), *text), item);
    if (!folder) return std::unexpected(folder.error());
    roots.push_back(*folder);
  }
  return roots;
}

Result<std::string> confinePath(const std::string& path, const std::vector<std::string>& roots, std::string_view what,
                                bool mustExist) {
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(fs::absolute(path, ec), ec);
  std::string list;
  for (const std::string& root : roots) {
    if (!ec && inside(resolved, root)) {
      if (!mustExist) return resolved.string();
      const auto kind = fs::status(resolved, ec).type();
      if (kind == fs::file_type::not_found) return fail(ErrorCode::NotFound, path + ": no such file");
      if (kind != fs::file_type::regular) return fail(ErrorCode::InvalidArgument, path + ": not a regular file");
      if (access(resolved.c_str(), R_OK) != 0) return fail(ErrorCode::Io, path + ": the daemon may not read it");
      return resolved.string();
    }
    list += (list.empty() ? "" : ", ") + root;
  }
  return fail(ErrorCode::InvalidArgument, std::string(what) + ": '" + path + "' is outside the folders allowed (" +
                                              (list.empty() ? "none" : list) + "; the config's daemon.allowed_roots)");
}

Error withoutFileContent(const Error& error, const std::string& path, std::string_view expected) {
  return {error.code, locationIn(error.message, path) + ": " + std::string(expected) +
                          " (the details are in the daemon's log: an error sent over the socket never quotes a file)"};
}

Result<std::string> confineToConfigRoots(const std::string& path, const std::string& configPath,
                                         const std::string& outDir, std::string_view what, bool mustExist) {
  auto config = loadRunConfig(configPath);
  if (!config) return std::unexpected(config.error());
  auto roots = allowedRoots(*config, configPath, outDir);
  if (!roots) return std::unexpected(roots.error());
  return confinePath(path, *roots, what, mustExist);
}

}  // namespace imp::config
