#include "runtime/ibr/coverage_map.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace imp::ibr {
namespace {

constexpr int kPanelW = 600, kPanelH = 460, kCaptionH = 40, kMargin = 24;
constexpr double kDirectionM = 0.06;  // the drawn length of a viewing direction

cv::Scalar bgrOf(const Eigen::Vector3f& rgb) { return cv::Scalar(rgb.z() * 255, rgb.y() * 255, rgb.x() * 255); }

// One orthographic panel over the board-frame axes (a, b): a to the right, b up.
class Panel {
 public:
  Panel(cv::Mat image, int a, int b, std::span<const Eigen::Vector3d> points) : img_(image), a_(a), b_(b) {
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const Eigen::Vector3d& p : points) {
      lo = lo.cwiseMin(Eigen::Vector2d(p[a], p[b]));
      hi = hi.cwiseMax(Eigen::Vector2d(p[a], p[b]));
    }
    const Eigen::Vector2d span = (hi - lo).cwiseMax(Eigen::Vector2d(0.1, 0.1));
    scale_ = std::min((img_.cols - 2 * kMargin) / span.x(), (img_.rows - 2 * kMargin - 20) / span.y());
    centre_ = (lo + hi) / 2;
  }
  cv::Point at(const Eigen::Vector3d& p) const {
    return {static_cast<int>(img_.cols / 2 + (p[a_] - centre_.x()) * scale_),
            static_cast<int>(img_.rows / 2 + 10 - (p[b_] - centre_.y()) * scale_)};
  }
  cv::Mat& image() { return img_; }

 private:
  cv::Mat img_;
  int a_, b_;
  double scale_ = 1;
  Eigen::Vector2d centre_;
};

void drawPanel(Panel& panel, const char* title, std::span<const SourceView> sources, const ProxyMesh& proxy,
               const std::vector<bool>& seen) {
  cv::putText(panel.image(), title, {10, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  for (std::size_t i = 0; i < proxy.vertices.size(); ++i)
    cv::circle(panel.image(), panel.at(proxy.vertices[i]), 1, seen[i] ? cv::Scalar(150, 150, 150) : cv::Scalar(30, 30, 230),
               cv::FILLED);
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const Eigen::Isometry3d T_board_cam = sources[i].T_cam_board.inverse();
    const Eigen::Vector3d c = T_board_cam.translation(), d = T_board_cam.linear().col(2);
    const cv::Scalar colour = bgrOf(sourceColour(static_cast<int>(i)));
    cv::line(panel.image(), panel.at(c), panel.at(c + d * kDirectionM), colour, 1, cv::LINE_AA);
    cv::circle(panel.image(), panel.at(c), 4, colour, cv::FILLED, cv::LINE_AA);
  }
}

}  // namespace

Coverage coverageMap(std::span<const SourceView> sources, const ProxyMesh& proxy) {
  Coverage out;
  std::vector<bool> seen(proxy.vertices.size(), false);
  for (std::size_t i = 0; i < proxy.vertices.size(); ++i) {
    const Eigen::Vector3d& X = proxy.vertices[i];
    seen[i] = !sources.empty() && chooseSource(X, sources.front().centre(), sources, 1.0) >= 0;
    out.seenVertices += seen[i];
  }
  std::vector<Eigen::Vector3d> points = proxy.vertices;
  for (const SourceView& s : sources) points.push_back(s.centre());
  out.image = cv::Mat(kPanelH + kCaptionH, 2 * kPanelW, CV_8UC3, cv::Scalar(250, 250, 250));
  Panel top(out.image(cv::Rect(0, 0, kPanelW, kPanelH)), 0, 1, points);
  Panel side(out.image(cv::Rect(kPanelW, 0, kPanelW, kPanelH)), 1, 2, points);
  drawPanel(top, "from above (x right, y away from the participant)", sources, proxy, seen);
  drawPanel(side, "from the side (y away, z up)", sources, proxy, seen);
  cv::line(out.image, {kPanelW, 0}, {kPanelW, kPanelH}, cv::Scalar(200, 200, 200));
  char caption[160];
  std::snprintf(caption, sizeof caption, "%zu captured views (dots: camera centres, lines: viewing directions); "
                "proxy vertices seen: %zu of %zu (red: none)", sources.size(), out.seenVertices, proxy.vertices.size());
  cv::putText(out.image, caption, {10, kPanelH + 26}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(20, 20, 20), 1,
              cv::LINE_AA);
  return out;
}

}  // namespace imp::ibr
