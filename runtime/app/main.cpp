// `imp`: the composition root. Reads config, asks the registry for backends, runs.
// Exit codes: 0 ok, 2 bad usage or config (the message names file and key),
// 1 runtime failure. Each subcommand lives in its own *_command.cpp.
#include <malloc.h>

#include <CLI/CLI.hpp>

#include "runtime/app/command.hpp"
#include "runtime/core/log.hpp"

namespace {

// libapriltag and OpenCV allocate and free blocks of a few MB every frame. glibc moves
// its mmap threshold with the allocation history, so in some runs those blocks were
// mmapped and unmapped every frame and page-faulted back in (68k instead of 14k minor
// faults over 120 detections, 5x the time). Fixed thresholds keep them in the heap.
void keepFrameBuffersInHeap() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace imp::app;
  keepFrameBuffersInHeap();
  imp::log::configureFromEnvironment();
  CLI::App app{"imp - runtime for interactive mixed prototyping stations"};
  app.set_version_flag("--version", std::string("imp ") + IMP_VERSION);
  app.require_subcommand(1);
  const Command commands[] = {addRunCommand(app), addDevicesCommand(app), addTrackCommand(app), addBenchCommand(app),
                              addCalibrateCommand(app), addDaemonCommand(app),
                              addFmuCommand(app), addSimPeerCommand(app), addBehaviorCommand(app),
                              addCaptureSceneCommand(app), addRecoverCommand(app), addReplayCommand(app),
                              addStudyCommand(app), addCtlCommand(app)};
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
  for (const Command& c : commands)
    if (c.parser->parsed()) return c.run();
  return kExitUsage;
}
