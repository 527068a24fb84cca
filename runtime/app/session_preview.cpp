#include "runtime/app/session_preview.hpp"

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "runtime/app/display_check.hpp"
#include "runtime/core/image_mat.hpp"

#ifdef IMP_HAVE_HIGHGUI
#include <opencv2/highgui.hpp>
#endif

namespace imp::app {
namespace {

constexpr const char* kWindow = "imp session (n next task, a abort task, m mark, q stop)";

}  // namespace

PreviewKey previewKey(int key) {
  PreviewKey k;
  study::OperatorCommand c;
  switch (key & 0xFF) {
    case 'n': c.cmd = "next-task"; break;
    case 'a': c.cmd = "abort-task"; break;
    case 'm': c.cmd = "mark"; break;
    case 'q': k.stopSession = true; return k;
    default: return k;
  }
  k.command = c;
  return k;
}

Result<std::unique_ptr<SessionPreview>> SessionPreview::open(std::shared_ptr<study::SessionRunner> runner) {
#ifndef IMP_HAVE_HIGHGUI
  (void)runner;
  return fail(ErrorCode::Unsupported, "--preview: this build has no OpenCV highgui (libopencv-highgui-dev)");
#else
  if (const std::string problem = displayProblem(); !problem.empty())
    return fail(ErrorCode::Unsupported, "--preview: " + problem + ": the operator's window needs a display");
  cv::namedWindow(kWindow, cv::WINDOW_AUTOSIZE);
  return std::unique_ptr<SessionPreview>(new SessionPreview(std::move(runner)));
#endif
}

SessionPreview::~SessionPreview() {
#ifdef IMP_HAVE_HIGHGUI
  cv::destroyWindow(kWindow);
#endif
}

void SessionPreview::show(const CompositedFrame& frame, double timeS) {
#ifdef IMP_HAVE_HIGHGUI
  if (frame.left.empty()) return;
  cv::Mat view = toMat(frame.left).clone();
  if (view.channels() == 4) cv::cvtColor(view, view, cv::COLOR_RGBA2BGR);
  char line[96];
  std::snprintf(line, sizeof line, "%.1f s  %s", timeS, runner_->finished() ? "session ended" : "session running");
  cv::putText(view, line, {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 255, 255}, 1, cv::LINE_AA);
  cv::imshow(kWindow, view);
  const PreviewKey k = previewKey(cv::waitKey(1));
  if (k.stopSession) runner_->requestEnd("stopped");
  if (!k.command) return;
  study::OperatorCommand c = *k.command;
  if (c.cmd == "mark") c.note = "mark " + std::to_string(++marks_) + " (key m)";
  runner_->post(c);
#else
  (void)frame, (void)timeS;
#endif
}

}  // namespace imp::app
