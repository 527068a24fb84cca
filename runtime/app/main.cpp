// `imp`: the composition root. Reads config, asks the registry for backends, runs.
// Exit codes: 0 ok, 2 bad usage or config (the message names file and key),
// 1 runtime failure.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "runtime/app/behavior_setup.hpp"
#include "runtime/app/bench_command.hpp"
#include "runtime/app/fmu_command.hpp"
#include "runtime/app/rig_builder.hpp"
#include "runtime/app/sim_peer_command.hpp"
#include "runtime/common/log.hpp"
#include "runtime/config/config_files.hpp"
#include "runtime/config/yaml_loader.hpp"
#include "runtime/pipeline/frame_loop.hpp"

namespace {

constexpr int kExitOk = 0, kExitFailure = 1, kExitUsage = 2;

struct RunArgs {
  std::string config = imp::config::kDefaultConfig;
  std::uint64_t frames = 0;
  std::string out;
  std::string record;
};

int reportError(const imp::Error& e, int code) {
  std::cerr << "imp: " << e.message << "\n";
  return code;
}

int exitCodeFor(const imp::Error& e) { return imp::app::isConfigError(e) ? kExitUsage : kExitFailure; }

imp::Result<imp::ParamNode> loadConfig(const std::string& path) {
  if (path.rfind(imp::config::kEmbeddedPrefix, 0) != 0 && !std::filesystem::exists(path))
    return imp::fail(imp::ErrorCode::NotFound, path + ": no such config file");
  return imp::config::loadYaml(path);
}

void printProgress(std::uint64_t done, std::uint64_t total) {
  if (total == 0 || (done % std::max<std::uint64_t>(1, total / 10) != 0 && done != total)) return;
  std::fprintf(stderr, "\rimp run: %llu/%llu frames (%3.0f%%)%s", static_cast<unsigned long long>(done),
               static_cast<unsigned long long>(total), 100.0 * done / total, done == total ? "\n" : "");
}

int runCommand(const RunArgs& args) {
  auto config = loadConfig(args.config);
  if (!config) return reportError(config.error(), kExitUsage);
  const imp::ParamNode* run = config->find("run");
  std::uint64_t frames = args.frames;
  std::string out = args.out;
  if (run != nullptr) {
    if (auto s = run->checkKeys({"frames", "out"}); !s) return reportError(s.error(), kExitUsage);
    auto f = run->getOr<std::int64_t>("frames", 0);
    auto o = run->getOr<std::string>("out", "out");
    if (!f) return reportError(f.error(), kExitUsage);
    if (!o) return reportError(o.error(), kExitUsage);
    if (frames == 0) frames = static_cast<std::uint64_t>(std::max<std::int64_t>(0, *f));
    if (out.empty()) out = *o;
  }
  if (out.empty()) out = "out";
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return reportError({imp::ErrorCode::Io, out + ": cannot create the output directory: " + ec.message()}, kExitFailure);

  imp::DeviceRegistry registry;
  imp::app::registerBackends(registry);
  auto rig = imp::app::buildRig(*config, registry, out);
  if (!rig) return reportError(rig.error(), exitCodeFor(rig.error()));

  imp::pipeline::LoopOptions options;
  options.frames = frames;
  options.recordDir = args.record;
  options.progress = printProgress;
  // The product's behaviour runs beside the loop (FMU thread or TCP link); a failure to start it
  // is reported and the run goes on without it.
  auto behavior = imp::app::startPrototypeBehavior(*config);
  if (!behavior) std::cerr << "imp run: behaviour failed: " << behavior.error().message << "\n";
  imp::pipeline::FrameLoop loop(*rig, options);
  auto stats = loop.run();
  if (behavior && *behavior) {
    (*behavior)->stop();
    std::cout << "imp run: " << imp::app::behaviorSummary(**behavior) << "\n";
  }
  if (!stats) return reportError(stats.error(), kExitFailure);
  const std::string statsPath = out + "/stats.json";
  if (auto s = imp::pipeline::writeTextFile(statsPath, stats->toJson()); !s) return reportError(s.error(), kExitFailure);
  std::cout << "imp run: " << stats->summaryLine() << "; stats in " << statsPath << "\n";
  return kExitOk;
}

int devicesCommand(const std::string& configPath) {
  auto config = loadConfig(configPath);
  if (!config) return reportError(config.error(), kExitUsage);
  imp::DeviceRegistry registry;
  imp::app::registerBackends(registry);
  const auto reports = imp::app::probeDevices(*config, registry, "out");
  bool requiredFailed = false, configFailed = false;
  for (const auto& r : reports) {
    std::printf("%-20s %-8s %-7s %s\n", r.key.c_str(), r.backend.c_str(), r.opened ? "opened" : "FAILED",
                r.detail.c_str());
    requiredFailed = requiredFailed || (!r.opened && r.required);
    configFailed = configFailed || r.configError;
  }
  if (configFailed) return kExitUsage;
  return requiredFailed ? kExitFailure : kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  imp::log::configureFromEnvironment();
  CLI::App app{"imp - runtime for interactive mixed prototyping stations"};
  app.set_version_flag("--version", std::string("imp ") + IMP_VERSION);
  app.require_subcommand(1);

  RunArgs runArgs;
  CLI::App* run = app.add_subcommand("run", "Run the pipeline on a rig config (default: the embedded sim rig)");
  run->add_option("--config", runArgs.config, "Run config YAML (rig, board, prototype, scenario)")
      ->capture_default_str();
  run->add_option("--frames", runArgs.frames, "Stop after N frames (default: the config's run.frames)");
  run->add_option("--out", runArgs.out, "Output directory for frames and stats.json (default: out)");
  run->add_option("--record", runArgs.record, "Record the camera frames into DIR for the replay backend");

  std::string devicesConfig = imp::config::kDefaultConfig;
  CLI::App* devices = app.add_subcommand("devices", "Open each configured device and report it");
  devices->add_option("--config", devicesConfig, "Run config YAML")->capture_default_str();

  const auto fmuCommand = imp::app::addFmuCommand(app);
  const auto simPeerCommand = imp::app::addSimPeerCommand(app);
  const auto benchCommand = imp::app::addBenchCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  if (run->parsed()) return runCommand(runArgs);
  if (devices->parsed()) return devicesCommand(devicesConfig);
  if (app.got_subcommand("fmu")) return fmuCommand();
  if (app.got_subcommand("sim-peer")) return simPeerCommand();
  if (app.got_subcommand("bench")) return benchCommand();
  return kExitUsage;
}
