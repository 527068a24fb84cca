// `imp behavior layout FILE`: the two frames of the TCP link, element by element, for
// the person wiring a Simulink model's TCP/IP Send and Receive blocks. FILE is a
// prototype file or a run config with a prototype.
#include <iostream>
#include <memory>

#include "runtime/app/command.hpp"
#include "runtime/behavior/wire_layout.hpp"
#include "runtime/core/yaml_loader.hpp"

namespace imp::app {
namespace {

struct LayoutArgs {
  std::string file;
};

Result<behavior::BehaviorConfig> behaviorOf(const std::string& file) {
  auto root = loadConfig(file);
  if (!root) return std::unexpected(root.error());
  const ParamNode* prototype = root->find("prototype");
  const ParamNode& node = prototype != nullptr ? *prototype : *root;
  auto section = node.at("behavior");
  if (!section) return std::unexpected(section.error());
  return behavior::parseBehaviorConfig(**section);
}

int printLayout(const LayoutArgs& args) {
  auto config = behaviorOf(args.file);
  if (!config) return reportError(config.error(), exitCodeFor(config.error()));
  if (config->tcp.where.empty() || config->states.empty())
    return reportError({ErrorCode::InvalidArgument, config->where + ": no `tcp:` link with `states` to lay out"},
                       kExitUsage);
  std::cout << behavior::layoutTable(behavior::wireLayout(*config));
  std::cout << "\nThe runtime listens on " << config->tcp.bind << ":" << config->tcp.port
            << " (start it first); events frames are sent only when an event happens.\n";
  return kExitOk;
}

}  // namespace

Command addBehaviorCommand(CLI::App& app) {
  auto args = std::make_shared<LayoutArgs>();
  CLI::App* behavior = app.add_subcommand("behavior", "The product's behaviour model and its link");
  CLI::App* layout = behavior->add_subcommand("layout", "Print the TCP link's event and state frames element by element");
  layout->add_option("FILE", args->file, "Prototype file, or a run config with a prototype")->required();
  behavior->require_subcommand(1);
  return {behavior, [args] { return printLayout(*args); }};
}

}  // namespace imp::app
