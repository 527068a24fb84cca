#include "runtime/pipeline/run_section.hpp"

namespace imp::pipeline {

Result<RunSection> parseRunSection(const ParamNode& config) {
  RunSection r;
  const ParamNode* run = config.find("run");
  if (run == nullptr || run->isNull()) return r;
  if (auto s = run->checkKeys({"frames", "out", "budget_hz"}); !s) return std::unexpected(s.error());
  auto frames = run->getOr<std::int64_t>("frames", 0);
  auto out = run->getOr<std::string>("out", r.out);
  if (!frames) return std::unexpected(frames.error());
  if (!out) return std::unexpected(out.error());
  if (run->has("frames") && (*frames < 1 || static_cast<std::uint64_t>(*frames) > kMaxRunFrames))
    return run->find("frames")->error("must be within [1, " + std::to_string(kMaxRunFrames) +
                                      "] (leave it out to run until the camera ends)");
  r.frames = static_cast<std::uint64_t>(*frames);
  r.out = *out;
  if (run->has("budget_hz")) {
    auto hz = run->get<double>("budget_hz");
    if (!hz) return std::unexpected(hz.error());
    // 1e308 Hz would be a 0 ms budget, where every stage is late and every press skipped.
    if (!(*hz >= 1 && *hz <= 1000)) return run->find("budget_hz")->error("must be within [1, 1000] Hz");
    r.budgetHz = *hz;
  }
  return r;
}

}  // namespace imp::pipeline
