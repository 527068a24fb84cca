#pragma once
// The client side of the daemon's control socket (JSON lines: one request a line, one
// reply a line): where the socket is by default, one request and its reply, and what a
// shell sees of the reply (`imp ctl`'s text, its exit codes).
#include <string>

#include "hal/result.hpp"
#include "runtime/core/json.hpp"

namespace imp::control {

// Where the daemon listens when systemd passes no socket and --socket is not given:
// $XDG_RUNTIME_DIR/imp/control.sock, or /run/imp/control.sock as root. `create` makes
// the folder (mode 0700: only this user reaches the socket through it) - the daemon
// does, a client does not.
Result<std::string> defaultSocketPath(bool create);

// Sends `request` and waits up to `timeoutMs` for its reply line.
Result<json::Json> sendRequest(const std::string& socketPath, const json::Json& request, int timeoutMs);

// `imp ctl`'s exit codes: the daemon did it, refused it (or was not there), or the
// arguments were wrong before anything was sent.
inline constexpr int kCtlOk = 0, kCtlRefused = 1, kCtlBadArguments = 2;

struct CtlOutput {
  int exitCode = kCtlOk;
  std::string out, err;  // stdout, stderr (each ends with a newline when not empty)
};
// What a reply shows: with `asJson` the reply line as the daemon wrote it; else an ok
// reply's members as "key: value" lines, and a refusal's reason as the daemon gave it.
CtlOutput presentReply(const json::Json& reply, bool asJson);

}  // namespace imp::control
