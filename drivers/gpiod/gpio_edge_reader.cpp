#include "drivers/gpiod/gpio_edge_reader.hpp"

#include "runtime/core/log.hpp"

namespace imp::drivers {

GpioEdgeReader::GpioEdgeReader(std::unique_ptr<GpioLines> lines, TimestampNs waitNs)
    : lines_(std::move(lines)), waitNs_(waitNs) {}

GpioEdgeReader::~GpioEdgeReader() { stop(); }

void GpioEdgeReader::start() {
  if (running_.load()) return;
  if (thread_.joinable()) thread_.join();  // one that stopped on an error
  running_.store(true);
  {
    std::lock_guard lock(errorMutex_);
    error_.reset();
  }
  thread_ = std::thread([this] { run(); });
}

void GpioEdgeReader::stop() {
  running_.store(false);
  if (thread_.joinable()) thread_.join();
}

Status GpioEdgeReader::take(std::vector<GpioEdge>& out) {
  for (GpioEdge e; queue_.tryPop(e);) out.push_back(e);
  std::lock_guard lock(errorMutex_);
  if (error_) return std::unexpected(*error_);
  return {};
}

void GpioEdgeReader::run() {
  std::vector<GpioEdge> read, ordered;
  auto fail = [this](const Error& e) {
    log::get("gpiod")->error("{}: reader stopped: {}", lines_->describe(), e.message);
    std::lock_guard lock(errorMutex_);
    error_ = e;
    running_.store(false);
  };
  while (running_.load(std::memory_order_relaxed)) {
    // Read after every wait, edge or not: a read with nothing new still moves
    // completeUntil on, which hands on the edges held back by the last one.
    if (auto w = lines_->waitEdges(waitNs_); !w) return fail(w.error());
    read.clear();
    ordered.clear();
    auto r = lines_->readEdges(read);
    if (!r) return fail(r.error());
    merger_.add(read, r->completeUntil, ordered);
    for (const GpioEdge& e : ordered)
      if (!queue_.tryPush(e)) overflows_.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace imp::drivers
