#pragma once
// What the console's HTTP API does apart from HTTP (issue 28), so that it is tested on
// strings alone: a page's request checked against the control requests' table and passed to
// the one dispatcher the control socket uses (no second implementation of any command); the
// study as the page draws it; every error a JSON object naming the field.
#include <functional>
#include <string>
#include <string_view>

#include "hal/result.hpp"
#include "runtime/core/json.hpp"

namespace imp::console {

// The daemon's handler of a control request: the reply line ({"ok": ...}).
using Dispatcher = std::function<std::string(const json::Json& request)>;

struct ApiReply {
  int status = 200;
  std::string body;  // JSON
};

// {"ok": false, "error": message, "field": field}
std::string apiError(std::string_view message, std::string_view field);

// POST /api/request: `body` one JSON request object. 400 for what is not one (naming the
// field), 403 for a request that drives the session without the operator's token, 409 for
// a refusal by the daemon (its reason as it gave it), 200 with the daemon's reply.
ApiReply postRequest(std::string_view body, bool isOperator, const Dispatcher& dispatch);

// The study file as the page draws it: groups, tasks (id, title, instruction), marker types,
// questionnaires with their items, scale and labels.
Result<json::Json> studyForPage(const std::string& studyFile);

}  // namespace imp::console
