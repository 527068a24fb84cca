// `imp ctl REQUEST [--field value ...]`: one control request to a running `imp daemon`
// from a shell. The requests and their fields come from runtime/control/requests.hpp,
// so this file only maps options to fields; exit 0 done, 1 refused (the daemon's reason
// on stderr, as it gave it) or not reachable, 2 bad arguments.
#include <iostream>
#include <map>

#include "runtime/app/command.hpp"
#include "runtime/control/control_client.hpp"
#include "runtime/control/requests.hpp"

namespace imp::app {
namespace {

struct CtlArgs {
  std::string socket;  // empty: the daemon's default
  bool json = false;
  int timeoutS = 15;   // stop-session waits up to 5 s for the frame loop
  std::map<std::string, std::map<std::string, std::string, std::less<>>, std::less<>> values;  // cmd -> field -> text
};

int runCtl(const CtlArgs& args, const control::RequestKind& kind) {
  auto request = control::buildRequest(kind.cmd, args.values.count(kind.cmd) ? args.values.at(std::string(kind.cmd))
                                                                               : decltype(args.values)::mapped_type{});
  if (!request) return reportError(request.error(), control::kCtlBadArguments);
  auto path = args.socket.empty() ? control::defaultSocketPath(false) : Result<std::string>(args.socket);
  if (!path) return reportError(path.error(), control::kCtlBadArguments);
  auto reply = control::sendRequest(*path, *request, args.timeoutS * 1000);
  if (!reply) return reportError(reply.error(), control::kCtlRefused);
  const control::CtlOutput shown = control::presentReply(*reply, args.json);
  std::cout << shown.out << std::flush;
  std::cerr << shown.err << std::flush;
  return shown.exitCode;
}

}  // namespace

Command addCtlCommand(CLI::App& app) {
  auto args = std::make_shared<CtlArgs>();
  CLI::App* ctl = app.add_subcommand("ctl", "Send one control request to a running imp daemon");
  ctl->add_option("--socket", args->socket,
                  "Control socket (default: $XDG_RUNTIME_DIR/imp/control.sock, or /run/imp/control.sock as root)");
  ctl->add_flag("--json", args->json, "Print the daemon's reply as the JSON line it sent");
  ctl->add_option("--timeout", args->timeoutS, "Seconds to wait for the reply")->check(CLI::Range(1, 600))->capture_default_str();
  ctl->require_subcommand(1);
  std::vector<std::pair<CLI::App*, const control::RequestKind*>> children;
  for (const control::RequestKind& kind : control::requests()) {
    CLI::App* sub = ctl->add_subcommand(std::string(kind.cmd), std::string(kind.help));
    sub->fallthrough();  // --socket and --json after the request too
    for (const control::RequestField& f : kind.fields) {
      const std::string cmd(kind.cmd), field(f.name);
      if (f.kind == control::RequestField::Kind::Flag) {
        sub->add_flag_function("--" + std::string(f.option),
                               [args, cmd, field](std::int64_t) { args->values[cmd][field] = "true"; }, std::string(f.help));
        continue;
      }
      auto* o = sub->add_option_function<std::string>(
          "--" + std::string(f.option), [args, cmd, field](const std::string& v) { args->values[cmd][field] = v; },
          std::string(f.help));
      if (f.required) o->required();
    }
    children.emplace_back(sub, &kind);
  }
  return {ctl, [args, children] {
            for (const auto& [sub, kind] : children)
              if (sub->parsed()) return runCtl(*args, *kind);
            return kExitUsage;
          }};
}

}  // namespace imp::app
