#pragma once
// Whether a window can open: Qt's highgui aborts the process when it cannot reach the
// display, so the display is checked first - set, and for a local X display ":N" its
// socket answers. Empty when fine, else what is wrong.
#include <string>

namespace imp::app {

std::string displayProblem();

}  // namespace imp::app
