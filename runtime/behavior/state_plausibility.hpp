#pragma once
// Whether a decoded state frame can be what the model meant: each element against what
// the prototype declares for it (type, range), and - for float elements - against the
// values a byte-swapped or misaligned frame produces (denormals like 3e-319, magnitudes
// beyond 1e15). A wrong byte order or element count decodes to such values silently;
// this turns them into one clear warning.
#include <span>
#include <string>
#include <vector>

#include "runtime/core/behavior_config.hpp"

namespace imp::behavior {

// Empty when plausible; else what is wrong with the first bad element, numbered from 1:
// "element 3 (md) = 3.1e-319, outside [-1, 9]".
std::string implausibleState(std::span<const double> values, const std::vector<StateBinding>& states,
                             ElementType type);

}  // namespace imp::behavior
