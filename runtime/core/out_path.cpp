#include "runtime/core/out_path.hpp"

#include <filesystem>

namespace imp::files {

namespace fs = std::filesystem;

std::string notUnderOut(const std::string& path) {
  if (path.empty()) return "is empty; a path relative to --out expected";
  const fs::path p(path);
  if (p.has_root_path()) return "'" + path + "' is not relative: it must be a relative path under --out";
  for (const fs::path& part : p)
    if (part == "..") return "'" + path + "' has a '..' component: it must be a relative path under --out";
  return "";
}

std::string underOut(const std::string& outDir, const std::string& path) {
  return (fs::path(outDir.empty() ? "." : outDir) / path).lexically_normal().string();
}

Status checkResolvesUnder(const std::string& outDir, const std::string& dir, const std::string& what) {
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(outDir.empty() ? "." : outDir, ec);
  if (ec) return fail(ErrorCode::Io, what + ": cannot resolve --out " + outDir + ": " + ec.message());
  const fs::path resolved = fs::weakly_canonical(dir, ec);
  if (ec) return fail(ErrorCode::Io, what + ": cannot resolve " + dir + ": " + ec.message());
  const fs::path rel = resolved.lexically_relative(root);
  if (rel.empty() || *rel.begin() == "..")
    return fail(ErrorCode::InvalidArgument, what + ": " + dir + " resolves to " + resolved.string() +
                                                ", outside --out " + root.string() + " (a link?)");
  return {};
}

}  // namespace imp::files
