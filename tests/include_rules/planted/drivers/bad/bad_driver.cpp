// A planted violation for the include_rules ctest: a driver that reaches into a stage.
#include "hal/switch.hpp"
#include "runtime/pipeline/frame_loop.hpp"
