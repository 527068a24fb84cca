#pragma once
// Paths a config names for output (the file display's `dir:` and `video:`): each lies under
// the run's --out folder, as the docs promise. An absolute path or a ".." component would
// let a rig config write anywhere the station may write (issue 30: `dir: /etc` wrote
// /etc/frame_000001.png from a run as root), so both are refused where the key is read.
#include <string>

#include "hal/result.hpp"

namespace imp::files {

// "" when `path` is a non-empty relative path with no ".." component, else why not (the
// caller puts the key's file:line in front).
std::string notUnderOut(const std::string& path);

// `outDir`/`path` for a path notUnderOut accepted.
std::string underOut(const std::string& outDir, const std::string& path);

// The folder `dir`, once created, still resolves inside `outDir`: a link planted under
// --out (frames -> /etc) is not followed out of it. `what` names the key for the error.
Status checkResolvesUnder(const std::string& outDir, const std::string& dir, const std::string& what);

// `base`/`relative` made folder by folder (base itself with its parents as it is: the
// --out that was named), each folder below it opened with O_NOFOLLOW: one that is a link
// is refused, never followed, naming it (issue 30, hostile pass 3, case 24: a link planted
// as a session's folder took its timeline and videos out of --out). A ".." is refused.
Status createFoldersNoFollow(const std::string& base, const std::string& relative);

}  // namespace imp::files
