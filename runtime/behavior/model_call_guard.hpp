#pragma once
// A crash inside a behaviour model's own code (SIGSEGV, SIGBUS, SIGFPE or SIGILL in
// fmi2DoStep, say) ends that model, not the station: the guarded call returns the signal
// instead of the process dying, and the caller never calls the model again (its instance
// is abandoned, its library stays loaded). Outside a guarded call these signals do what
// they did before: the earlier handler (a sanitizer's), or the default core dump.
//
// The limit: a model that wrote over our memory before it crashed can still bring the
// process down later. The call is a plain C call, so jumping out of it skips no C++
// destructor of ours; keep the callable a thin wrapper around the model's function.
#include <utility>

namespace imp::behavior {

namespace detail {
using ModelCall = int (*)(void* context);
// The signal that ended `call(context)` (its result then undefined), or 0 with `result` set.
int runGuarded(ModelCall call, void* context, int& result);
}  // namespace detail

// Runs `call()` (returns the FMU's int status); 0 and the status in `result`, or the signal.
template <class Call>
int guardedModelCall(Call&& call, int& result) {
  return detail::runGuarded([](void* c) { return (*static_cast<Call*>(c))(); }, static_cast<void*>(&call), result);
}

// "SIGSEGV (segmentation fault)" for messages.
const char* signalDescription(int signal);

}  // namespace imp::behavior
