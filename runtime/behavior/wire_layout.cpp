#include "runtime/behavior/wire_layout.hpp"

#include <cmath>
#include <cstdio>

namespace imp::behavior {
namespace {

const char* typeName(ElementType t) {
  switch (t) {
    case ElementType::Double: return "double";
    case ElementType::Single: return "single";
    case ElementType::Int32: return "int32";
    case ElementType::Uint8: return "uint8";
  }
  return "?";
}

const char* eventMeaning(EventMode mode) {
  switch (mode) {
    case EventMode::Add: return "counter: +1 per press, cumulative";
    case EventMode::Set: return "value, set on each change";
    case EventMode::Detents: return "signed detent counter: the knob's turns, cumulative";
    case EventMode::Auto: return "counter (Integer input) or value";
  }
  return "";
}

void addRow(FrameLayout& frame, std::size_t size, std::string name, std::string variable, std::string meaning,
            ValueDeclaration value) {
  LayoutRow row{static_cast<int>(frame.rows.size()) + 1, std::move(name), std::move(variable), std::move(meaning),
                std::move(value), frame.frameBytes, size};
  frame.frameBytes += size;
  frame.rows.push_back(std::move(row));
}

void appendTable(std::string& out, const char* title, const FrameLayout& frame, bool raw) {
  char line[256];
  out += title;
  out += raw ? " (" + std::to_string(frame.rows.size()) + " elements, " + std::to_string(frame.frameBytes) + " bytes)\n"
             : " (" + std::to_string(frame.rows.size()) + " names)\n";
  std::snprintf(line, sizeof line, "  %-4s %-16s %-16s %-8s %-16s %-8s %-9s %s\n", "elem", "name", "variable", "type",
                "range", "unit", raw ? "bytes" : "", "meaning");
  out += line;
  for (const LayoutRow& r : frame.rows) {
    const std::string bytes = raw ? std::to_string(r.firstByte) + "-" + std::to_string(r.firstByte + r.bytes - 1) : "";
    std::snprintf(line, sizeof line, "  %-4d %-16s %-16s %-8s %-16s %-8s %-9s %s\n", r.element, r.name.c_str(),
                  r.variable.c_str(), toString(r.value.type), rangeText(r.value).c_str(),
                  r.value.unit.empty() ? "-" : r.value.unit.c_str(), bytes.c_str(), r.meaning.c_str());
    out += line;
  }
}

}  // namespace

std::string rangeText(const ValueDeclaration& value) {
  if (!value.min && !value.max) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "[%g, %g]", value.min.value_or(-INFINITY), value.max.value_or(INFINITY));
  return text;
}

WireLayout wireLayout(const BehaviorConfig& config) {
  WireLayout layout;
  const bool raw = config.tcp.format == WireFormat::Raw;
  const std::size_t size = raw ? elementSize(config.tcp.raw.type) : 0;
  for (const EventBinding& e : config.events)
    addRow(layout.events, size, e.event, e.variable, eventMeaning(e.mode), e.value);
  for (const StateBinding& s : config.states) addRow(layout.states, size, s.state, s.variable, "", s.value);
  if (raw && config.tcp.seqElement) {
    addRow(layout.events, size, "seq", "-", "sequence number of the newest event", {});
    addRow(layout.states, size, "seq", "-", "echo of the events frame's seq", {});
  }
  layout.format = raw ? std::string("raw: ") + typeName(config.tcp.raw.type) + ", " +
                            (config.tcp.raw.order == ByteOrder::Big ? "big-endian" : "little-endian")
                      : "jsonl: one JSON object per line";
  return layout;
}

std::string frameSummary(const BehaviorConfig& config, const FrameLayout& frame) {
  if (config.tcp.format != WireFormat::Raw) return std::to_string(frame.rows.size()) + " names per JSON line";
  return std::to_string(frame.rows.size()) + " elements of " + typeName(config.tcp.raw.type) + ", " +
         (config.tcp.raw.order == ByteOrder::Big ? "big-endian" : "little-endian") + ", " +
         std::to_string(frame.frameBytes) + " bytes per frame";
}

std::string layoutTable(const WireLayout& layout) {
  const bool raw = layout.format.rfind("raw", 0) == 0;
  std::string out = "wire format: " + layout.format + "\n\n";
  appendTable(out, "events frame, runtime -> model (TCP/IP Receive block)", layout.events, raw);
  out += "\n";
  appendTable(out, "state frame, model -> runtime (TCP/IP Send block)", layout.states, raw);
  return out;
}

}  // namespace imp::behavior
