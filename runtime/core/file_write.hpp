#pragma once
// Writing result files so that a failure says why and never leaves half a file: the
// text goes to a temporary beside the target and replaces it by rename() only when
// it is all on disk. A full disk is named as such, with what is free.
#include <string>

#include "hal/result.hpp"

namespace imp::files {

Status writeAtomically(const std::string& path, const std::string& text);

// Why writing `path` just failed: errno's reason, or that its file system is full.
std::string writeFailureReason(const std::string& path, int savedErrno);

}  // namespace imp::files
