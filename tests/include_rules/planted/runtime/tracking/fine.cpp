// Allowed: a stage on hal/ and runtime/core/.
#include "hal/stereo_camera.hpp"
#include "runtime/core/log.hpp"
