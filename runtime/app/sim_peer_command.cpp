#include "runtime/app/command.hpp"

#include <csignal>
#include <iostream>
#include <memory>

#include "runtime/app/run_setup.hpp"
#include "runtime/behavior/sim_peer.hpp"
#include "runtime/core/config_files.hpp"
#include "runtime/behavior/create_behavior.hpp"

namespace imp::app {

namespace {

std::atomic<bool> gStop{false};
extern "C" void onSignal(int) { gStop = true; }

struct PeerArgs {
  std::string config = config::kDefaultConfig;
  behavior::SimPeerOptions options;
};

int runPeer(const PeerArgs& args) {
  auto bc = behavior::loadPrototypeBehavior(args.config);
  if (!bc) {
    std::cerr << "imp sim-peer: " << bc.error().message << "\n";
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::cerr << "imp sim-peer: playing " << bc->fmuPath << " for the runtime on "
            << (args.options.host.empty() ? bc->tcp.bind : args.options.host) << ":"
            << (args.options.port != 0 ? args.options.port : bc->tcp.port) << "\n";
  auto stats = behavior::runSimPeer(*bc, args.options, gStop);
  if (!stats) {
    std::cerr << "imp sim-peer: " << stats.error().message << "\n";
    return stats.error().code == ErrorCode::Internal ? 1 : 2;
  }
  std::cerr << "imp sim-peer: " << stats->steps << " steps, " << stats->eventFrames << " event frames in, "
            << stats->stateFrames << " state frames out, " << stats->connections << " connections\n";
  return 0;
}

}  // namespace

Command addSimPeerCommand(CLI::App& app) {
  auto args = std::make_shared<PeerArgs>();
  CLI::App* peer = app.add_subcommand("sim-peer", "Play the live simulator over the TCP behaviour link (tests, demos)");
  peer->add_option("--config", args->config, "Run config whose prototype.behavior gives model, mapping and wire")
      ->capture_default_str();
  peer->add_option("--host", args->options.host, "Runtime address (default: behavior.tcp.bind)");
  peer->add_option("--port", args->options.port, "Runtime port (default: behavior.tcp.port)");
  peer->add_option("--duration", args->options.duration, "Stop after S seconds (default: until Ctrl-C)");
  peer->add_flag("--echo", args->options.echo, "Answer each events frame at once with a state frame");
  return {peer, [args] { return runPeer(*args); }};
}

}  // namespace imp::app
