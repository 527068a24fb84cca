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

#ifdef IMP_HAVE_DRIVER_FILE
// "at byte 8200 (363620 bytes), at byte ..."
std::string stretches(const drivers::AviRecovery& r) {
  std::string out;
  for (const drivers::AviWalk::Damage& d : r.skipped)
    out += (out.empty() ? "at byte " : ", at byte ") + std::to_string(d.offset) + " (" + std::to_string(d.bytes) + " bytes)";
  return out;
}

// Damage it could not get past: the frames before it are kept beside the original, which is
// left as it was, and the exit is 2 (bad input) naming where the damage starts.
int reportDamage(const std::string& file, const drivers::AviRecovery& r) {
  const std::string kept = r.writtenTo.empty() ? "no complete frame before it, nothing written"
                                               : std::to_string(r.frames) + " frames kept in " + r.writtenTo;
  return reportError({ErrorCode::InvalidArgument, file + ": damaged from byte " + std::to_string(r.skipped.back().offset) +
                                                      " to the end, no frame chunk after it: " + kept + "; " + file +
                                                      " left as it was"},
                     kExitUsage);
}
#endif

int recover(const RecoverArgs& args) {
#ifdef IMP_HAVE_DRIVER_FILE
  auto r = drivers::recoverAvi(args.file);
  if (!r) return reportError(r.error(), exitCodeFor(r.error()));
  if (r->wasFinalized) {
    std::cout << "imp recover-video: " << args.file << " was closed properly; nothing to do\n";
    return kExitOk;
  }
  if (r->unresynced) return reportDamage(args.file, *r);
  if (!r->skipped.empty()) {
    std::cout << "imp recover-video: " << args.file << ": damaged data skipped " << stretches(*r) << "; " << r->frames
              << " frames kept, " << r->bytesCut << " bytes of a partial frame cut, index written to " << r->writtenTo
              << "; " << args.file << " left as it was\n";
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
