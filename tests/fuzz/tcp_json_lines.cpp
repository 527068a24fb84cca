// The JSON-lines TCP link's state lines: the peer's bytes cut at '\n' as TcpBehavior cuts
// them, each line parsed for "seq" and "state", and what was read written back and read again.
#include <cmath>
#include <string_view>
#include <vector>

#include "runtime/behavior/json_lines.hpp"
#include "runtime/behavior/raw_codec.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using namespace imp::behavior;

// The values a line carried survive our own encoding of them (the runtime's event lines use
// the same writer): names, order and numbers.
void roundTrip(const JsonFrame& frame) {
  std::vector<std::string> names;
  std::vector<double> values;
  for (const auto& [name, value] : frame.values) {
    if (!std::isfinite(value)) return;  // has no JSON text: encoded as 0 on purpose
    names.push_back(name), values.push_back(value);
  }
  const std::string line = encodeJsonLine("state", 7, names, values);
  auto back = parseJsonLine(std::string_view(line).substr(0, line.size() - 1), "state");
  if (!back || back->values.size() != names.size()) std::abort();
  for (std::size_t k = 0; k < names.size(); ++k)
    if (back->values[k].first != names[k] || back->values[k].second != values[k]) std::abort();
}

}  // namespace

IMP_FUZZ_ENTRY {
  std::string_view rest = imp::fuzz::text(data, size);
  for (std::size_t nl; (nl = rest.find('\n')) != std::string_view::npos; rest.remove_prefix(nl + 1)) {
    const std::string_view line = rest.substr(0, nl);
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    auto frame = parseJsonLine(line, "state");
    if (!frame) continue;
    (void)echoedSequence(frame->seq.value_or(0.0));
    roundTrip(*frame);
  }
  return 0;
}
