#include "runtime/behavior/create_behavior.hpp"

#include "runtime/behavior/fmu_behavior.hpp"
#include "runtime/behavior/tcp_behavior.hpp"

namespace imp::behavior {

Result<std::unique_ptr<Behavior>> createBehavior(const BehaviorConfig& config) {
  if (config.kind == "tcp") {
    auto b = TcpBehavior::create(config);
    if (!b) return std::unexpected(b.error());
    return std::unique_ptr<Behavior>(std::move(*b));
  }
  auto b = FmuBehavior::create(config);
  if (!b) return std::unexpected(b.error());
  return std::unique_ptr<Behavior>(std::move(*b));
}

}  // namespace imp::behavior
