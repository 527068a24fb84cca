// Bytes from a client of the daemon's control socket, as the server frames and parses them.
// The handler answers as the daemon's does - echoing what the client sent in its replies -
// and every reply must come back as one line holding one JSON object with "ok".
#include "runtime/control/control_server.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using imp::json::Json;

std::string answer(const Json& request) {
  const auto cmd = imp::json::getString(request, "cmd");
  if (!cmd) return imp::control::errorReply("a request needs \"cmd\"");
  if (*cmd == "status") return imp::control::okReply({{"state", "running"}, {"session", request.value("name", Json())}});
  if (*cmd == "start-session")
    return imp::control::okReply({{"session", imp::json::getString(request, "name").value_or("")}});
  return imp::control::errorReply("unknown command '" + *cmd + "'");
}

void checkReplies(const std::string& out) {
  std::size_t at = 0;
  for (std::size_t nl; (nl = out.find('\n', at)) != std::string::npos; at = nl + 1) {
    auto reply = imp::json::parseJson(std::string_view(out).substr(at, nl - at), "reply");
    if (!reply || !reply->is_object() || !reply->contains("ok")) std::abort();
  }
  if (at != out.size()) std::abort();  // a reply without its newline
}

}  // namespace

IMP_FUZZ_ENTRY {
  // The input arrives in two reads, split where its first byte says, as a socket may cut it.
  if (size == 0) return 0;
  const std::size_t cut = data[0] % size;
  std::string in, out;
  in.append(reinterpret_cast<const char*>(data) + 1, cut > 0 ? cut - 1 : 0);
  if (imp::control::answerRequests(in, out, answer) == imp::control::Framing::Ok) {
    in.append(reinterpret_cast<const char*>(data) + std::max<std::size_t>(cut, 1), size - std::max<std::size_t>(cut, 1));
    (void)imp::control::answerRequests(in, out, answer);
  }
  checkReplies(out);
  return 0;
}
