#include "runtime/behavior/model_call_guard.hpp"

#include <setjmp.h>
#include <signal.h>

#include <cstddef>
#include <cstring>
#include <memory>
#include <mutex>

namespace imp::behavior {
namespace {

constexpr int kSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL};
struct sigaction gPrevious[NSIG];

// The jump target of the guarded call running on this thread, if any.
thread_local sigjmp_buf* tJump = nullptr;

void chainToPrevious(int sig, siginfo_t* info, void* context) {
  const struct sigaction& prev = gPrevious[sig];
  if ((prev.sa_flags & SA_SIGINFO) != 0 && prev.sa_sigaction != nullptr) return prev.sa_sigaction(sig, info, context);
  if (prev.sa_handler != SIG_DFL && prev.sa_handler != SIG_IGN && prev.sa_handler != nullptr)
    return prev.sa_handler(sig);
  // The default action: returning re-runs the faulting instruction, which now dumps core;
  // a signal sent by kill() or raise() is sent again.
  signal(sig, SIG_DFL);
  if (info == nullptr || info->si_code <= 0) raise(sig);
}

void onFault(int sig, siginfo_t* info, void* context) {
  if (sigjmp_buf* jump = tJump) {
    tJump = nullptr;
    siglongjmp(*jump, sig);  // SA_NODEFER: the signal is not left blocked behind us
  }
  chainToPrevious(sig, info, context);
}

void installHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : kSignals) {
      struct sigaction action {};
      action.sa_sigaction = onFault;
      action.sa_flags = SA_SIGINFO | SA_ONSTACK | SA_NODEFER;
      sigemptyset(&action.sa_mask);
      sigaction(sig, &action, &gPrevious[sig]);
    }
  });
}

// A model that overflows its stack faults with no stack left for the handler: each thread
// that calls models gets an alternate one.
void ensureAltStack() {
  thread_local std::unique_ptr<char[]> stack;
  if (stack) return;
  stack_t current{};
  if (sigaltstack(nullptr, &current) == 0 && (current.ss_flags & SS_DISABLE) == 0) return;  // one is set already
  constexpr std::size_t kSize = 64 * 1024;
  stack.reset(new char[kSize]);
  stack_t alt{};
  alt.ss_sp = stack.get();
  alt.ss_size = kSize;
  sigaltstack(&alt, nullptr);
}

}  // namespace

namespace detail {
int runGuarded(ModelCall call, void* context, int& result) {
  installHandlers();
  ensureAltStack();
  sigjmp_buf* const outer = tJump;  // a guarded call inside a guarded call keeps the outer one
  sigjmp_buf jump;
  // No signal mask saved: a syscall per call would cost more than the model's step.
  if (const int sig = sigsetjmp(jump, 0); sig != 0) {
    tJump = outer;
    return sig;
  }
  tJump = &jump;
  result = call(context);
  tJump = outer;
  return 0;
}
}  // namespace detail

const char* signalDescription(int signal) {
  switch (signal) {
    case SIGSEGV: return "SIGSEGV (segmentation fault)";
    case SIGBUS: return "SIGBUS (bus error)";
    case SIGFPE: return "SIGFPE (arithmetic fault)";
    case SIGILL: return "SIGILL (illegal instruction)";
  }
  return strsignal(signal);
}

}  // namespace imp::behavior
