// `imp recover-video FILE.avi`: the video of a run that was killed (SIGKILL, a power cut)
// made playable again - the frames that reached the disk kept, the index written.
#include <iostream>
#include <memory>

#include "runtime/app/command.hpp"
#ifdef IMP_HAVE_DRIVER_FILE
#include "drivers/file/avi_recovery.hpp"
#endif

namespace imp::app {
namespace {

struct RecoverArgs {
  std::string file;
};

int recover(const RecoverArgs& args) {
#ifdef IMP_HAVE_DRIVER_FILE
  auto r = drivers::recoverAvi(args.file);
  if (!r) return reportError(r.error(), exitCodeFor(r.error()));
  if (r->wasFinalized) {
    std::cout << "imp recover-video: " << args.file << " was closed properly; nothing to do\n";
    return kExitOk;
  }
  std::cout << "imp recover-video: " << args.file << ": " << r->frames << " frames kept, " << r->bytesCut
            << " bytes of a partial frame cut, index written\n";
  return kExitOk;
#else
  return reportError({ErrorCode::Unsupported, "this imp was built without the file driver"}, kExitFailure);
#endif
}

CLI::App* recoverOptions(CLI::App& app, RecoverArgs& a) {
  CLI::App* cmd = app.add_subcommand("recover-video", "Mend the AVI of a run that was killed before it closed it");
  cmd->add_option("FILE", a.file, "The Motion-JPEG AVI (e.g. out/frames.avi)")->required();
  return cmd;
}

}  // namespace

Command addRecoverCommand(CLI::App& app) { return addCommand<RecoverArgs>(app, recoverOptions, recover); }

}  // namespace imp::app
