#pragma once
// `imp sim-peer`: plays the live-simulator side of the TCP behaviour link (see sim_peer.hpp).
#include <CLI/CLI.hpp>

#include <functional>

namespace imp::app {

std::function<int()> addSimPeerCommand(CLI::App& app);

}  // namespace imp::app
