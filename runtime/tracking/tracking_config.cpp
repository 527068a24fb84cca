#include "runtime/tracking/tracking_config.hpp"

namespace imp::tracking {
namespace {

template <class T>
Status read(const ParamNode& n, std::string_view key, T& out, bool (*valid)(T), const char* rule) {
  auto v = n.getOr<T>(key, out);
  if (!v) return std::unexpected(v.error());
  if (!valid(*v)) return n.at(key).value()->error(rule);
  out = *v;
  return {};
}

}  // namespace

Result<TrackingConfig> parseTrackingConfig(const ParamNode& n) {
  TrackingConfig c;
  if (auto s = n.checkKeys({"family", "decimate", "threads", "sharpening", "blur_sigma", "refine_edges",
                            "min_white_black_diff", "search", "full_frame_every", "huber_px", "max_iterations", "refine", "filter"});
      !s)
    return std::unexpected(s.error());
  double decimate = c.detector.decimate, blur = c.detector.blurSigma;
  Status s = read<std::string>(n, "family", c.detector.family, [](std::string) { return true; }, "");
  if (s) s = read<double>(n, "decimate", decimate, [](double v) { return v >= 1 && v <= 8; }, "must be 1..8");
  if (s) s = read<int>(n, "threads", c.detector.threads, [](int v) { return v >= 1 && v <= 64; }, "must be 1..64");
  if (s) s = read<double>(n, "sharpening", c.detector.sharpening, [](double v) { return v >= 0 && v <= 2; }, "must be 0..2");
  if (s) s = read<double>(n, "blur_sigma", blur, [](double v) { return v >= 0 && v <= 5; }, "must be 0..5");
  if (s) s = read<bool>(n, "refine_edges", c.detector.refineEdges, [](bool) { return true; }, "");
  if (s) s = read<int>(n, "min_white_black_diff", c.detector.minWhiteBlackDiff, [](int v) { return v >= 0 && v <= 255; }, "must be 0..255");
  if (s) s = read<int>(n, "full_frame_every", c.roi.fullFrameEvery, [](int v) { return v >= 0; }, "must be >= 0");
  std::string search = c.roi.tileSearch ? "tiles" : "full";
  if (s) s = read<std::string>(n, "search", search, [](std::string v) { return v == "full" || v == "tiles"; },
                               "must be full or tiles");
  c.roi.tileSearch = search == "tiles";
  if (s) s = read<bool>(n, "refine", c.tracker.refine, [](bool) { return true; }, "");
  if (s) s = read<double>(n, "huber_px", c.tracker.lm.huberPx, [](double v) { return v >= 0; }, "must be >= 0");
  if (s) s = read<int>(n, "max_iterations", c.tracker.lm.maxIterations, [](int v) { return v >= 1 && v <= 1000; }, "must be 1..1000");
  if (!s) return std::unexpected(s.error());
  c.detector.decimate = static_cast<float>(decimate);
  c.detector.blurSigma = static_cast<float>(blur);
  if (const ParamNode* f = n.find("filter")) {
    if (auto k = f->checkKeys({"enabled", "min_cutoff_hz", "beta", "derivative_cutoff_hz"}); !k) return std::unexpected(k.error());
    Status fs = read<bool>(*f, "enabled", c.filter.enabled, [](bool) { return true; }, "");
    if (fs) fs = read<double>(*f, "min_cutoff_hz", c.filter.minCutoffHz, [](double v) { return v > 0; }, "must be > 0");
    if (fs) fs = read<double>(*f, "beta", c.filter.beta, [](double v) { return v >= 0; }, "must be >= 0");
    if (fs) fs = read<double>(*f, "derivative_cutoff_hz", c.filter.derivativeCutoffHz, [](double v) { return v > 0; }, "must be > 0");
    if (!fs) return std::unexpected(fs.error());
  }
  return c;
}

}  // namespace imp::tracking
