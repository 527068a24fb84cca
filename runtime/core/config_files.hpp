#pragma once
// Where config text comes from: the disk, or the copy of config/ compiled into the
// binary ("embedded:sim/hot-mixer.yaml"), so `imp run` works from any directory.
#include <cstdint>
#include <string>
#include <vector>

#include "hal/result.hpp"

namespace imp::config {

inline constexpr const char* kEmbeddedPrefix = "embedded:";
inline constexpr const char* kDefaultConfig = "embedded:sim/hot-mixer.yaml";

// Config files are small: anything larger is a mistake (or an attack on the daemon).
inline constexpr std::uintmax_t kMaxTextFileBytes = 4u << 20;

// A regular file of at most kMaxTextFileBytes, or an embedded one; errors name the path.
Result<std::string> readTextFile(const std::string& path);
// `relative` as seen from the file `base` (an embedded base gives an embedded path).
std::string resolveRelative(const std::string& base, const std::string& relative);
// `path` as it names the same file from any working directory: made absolute (and
// normal), or an embedded path as it is. For paths kept in files read later (issue 30).
std::string absolutePath(const std::string& path);
// Paths of the embedded files, e.g. "sim/hot-mixer.yaml".
std::vector<std::string> embeddedFiles();

}  // namespace imp::config
