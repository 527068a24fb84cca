#include "runtime/bench/soak_samples.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace imp::bench {

Footprint processFootprint() {
  Footprint f;
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  if (statm >> pages >> resident) f.rssMb = static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1 << 20);
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator("/proc/self/fd", ec); !ec && it != std::filesystem::directory_iterator();
       it.increment(ec))
    ++f.fds;
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("Threads:", 0) == 0) f.threads = std::stol(line.substr(8));
  return f;
}

Footprint SoakSamples::growth() const {
  if (samples_.size() < 2) return {};
  const Footprint& a = samples_.front().at;
  const Footprint& b = samples_.back().at;
  return {b.rssMb - a.rssMb, b.fds - a.fds, b.threads - a.threads};
}

std::optional<double> SoakSamples::rssSlopeMbPer100k() const {
  if (samples_.size() < 2) return std::nullopt;
  double meanX = 0, meanY = 0;
  for (const FootprintSample& s : samples_) meanX += static_cast<double>(s.frame), meanY += s.at.rssMb;
  meanX /= static_cast<double>(samples_.size());
  meanY /= static_cast<double>(samples_.size());
  double sxy = 0, sxx = 0;
  for (const FootprintSample& s : samples_) {
    const double dx = static_cast<double>(s.frame) - meanX;
    sxy += dx * (s.at.rssMb - meanY);
    sxx += dx * dx;
  }
  if (sxx <= 0) return std::nullopt;
  return sxy / sxx * 100'000;
}

}  // namespace imp::bench
