#pragma once
// `bench soak --session`: the soak with what the daemon runs beside its loop (issue 29) -
// the session desk with a session started on it, its control server on a socket of its
// own, and a client that asks for the status every 100 ms as `imp ctl` and the console
// do, then stops the session - so that what those grow is in the soak's footprint.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "runtime/control/control_server.hpp"
#include "runtime/core/json.hpp"
#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/session_desk.hpp"

namespace imp::bench {

struct SoakSessionFigures {
  std::uint64_t requests = 0, replies = 0, errors = 0;  // the client's status requests
  std::uint64_t sessionFrames = 0;                      // what the session's summary counted
  std::string summary;                                  // its file
};

class SoakSession {
 public:
  // The desk and its server under `dir`, the session named "soak" started at once.
  static Result<std::unique_ptr<SoakSession>> open(const std::string& configPath, const std::string& dir);
  ~SoakSession();

  // The loop's hooks feed the desk; the station's counts go to it every frame.
  void feed(pipeline::LoopOptions& options);
  void count(std::uint64_t frames, std::uint64_t switchEvents, std::uint64_t knobEvents) {
    desk_.count(frames, switchEvents, knobEvents);
  }
  // Stops the client, then the session: its figures.
  Result<SoakSessionFigures> finish();

 private:
  SoakSession(const std::string& configPath, const std::string& dir);
  void poll();

  std::string dir_;
  pipeline::SessionDesk desk_;
  std::unique_ptr<control::ControlServer> server_;
  std::atomic<bool> stop_{false};
  std::thread client_;
  SoakSessionFigures figures_;
};

json::Json soakSessionJson(const SoakSessionFigures& f);

}  // namespace imp::bench
