#pragma once
// Paths that arrive over the daemon's control socket (load-prototype's "path",
// start-session's "study" and "dir"): resolved - symlinks and ".." included - and
// confined to the folders the daemon's config allows, and errors of reading them told
// without what was read (DESIGN.md: "its paths are confined to allowed roots, and no
// error echoes the content of a file it could not parse"). Issue 30: a load-prototype
// of a root-only file returned its first line inside "unknown key '...'".
//
//   daemon:
//     allowed_roots: [/srv/imp/prototypes, studies]   # relative: to the config's folder
//
// Without the key: the config's own folder and the daemon's --out folder.
#include <string>
#include <string_view>
#include <vector>

#include "hal/param_tree.hpp"
#include "hal/result.hpp"

namespace imp::config {

// The roots of `config`'s daemon.allowed_roots (each an existing folder, resolved), or the
// default: the folder of `configPath` (when it is on disk) and `outDir`.
Result<std::vector<std::string>> allowedRoots(const ParamNode& config, const std::string& configPath,
                                              const std::string& outDir);

// `path` resolved, when it lies inside one of `roots`; `what` names where it came from
// ("load-prototype \"path\""). With `mustExist`, a missing path or one that is not a
// regular file is refused here, in words of our own.
Result<std::string> confinePath(const std::string& path, const std::vector<std::string>& roots, std::string_view what,
                                bool mustExist);

// `path` confined to the roots of the run config at `configPath` as it reads now (read
// again: an edit of its allowed_roots counts from the next request).
Result<std::string> confineToConfigRoots(const std::string& path, const std::string& configPath,
                                         const std::string& outDir, std::string_view what, bool mustExist);

// An error of reading the file `path`, told without its content: the file, the line and
// column the error gives (when it is about `path` itself), and what was `expected`.
Error withoutFileContent(const Error& error, const std::string& path, std::string_view expected);

}  // namespace imp::config
