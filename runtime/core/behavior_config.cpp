#include "runtime/core/behavior_config.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace imp::behavior {

std::vector<std::string> fmuSearchDirs(const std::string& configFile) {
  std::vector<std::string> dirs;
  if (!configFile.empty() && configFile.rfind("embedded:", 0) != 0 && configFile.rfind("test:", 0) != 0)
    dirs.push_back(fs::path(configFile).parent_path().string());
  if (const char* env = std::getenv("IMP_FMU_PATH")) {
    std::stringstream list(env);
    for (std::string dir; std::getline(list, dir, ':');)
      if (!dir.empty()) dirs.push_back(dir);
  }
#ifdef IMP_BUILD_FMU_DIR
  dirs.emplace_back(IMP_BUILD_FMU_DIR);
#endif
#ifdef IMP_INSTALL_FMU_DIR
  dirs.emplace_back(IMP_INSTALL_FMU_DIR);
#endif
  return dirs;
}

Result<std::string> resolveFmuPath(const std::string& path, const std::string& configFile) {
  std::error_code ec;
  if (fs::path(path).is_absolute()) {
    if (fs::exists(path, ec)) return path;
    return fail(ErrorCode::NotFound, path + ": no such FMU file");
  }
  std::string tried;
  for (const auto& dir : fmuSearchDirs(configFile)) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / path;
    if (fs::exists(candidate, ec)) return candidate.string();
    tried += (tried.empty() ? "" : ", ") + (dir.empty() ? std::string(".") : dir);
  }
  return fail(ErrorCode::NotFound, "FMU '" + path + "' not found (looked in: " + (tried.empty() ? "-" : tried) + ")");
}

DetentCounter::DetentCounter(const EventBinding& binding)
    : perDetentDeg_(binding.perDetentDeg > 0 ? binding.perDetentDeg : 1), wrapDeg_(binding.wrapDeg),
      lastDeg_(binding.value.min.value_or(0)) {}

double DetentCounter::delta(double angleDeg) {
  if (!std::isfinite(angleDeg)) return 0;
  double step = angleDeg - lastDeg_;
  if (wrapDeg_ > 0) step = std::remainder(step, wrapDeg_);
  lastDeg_ = angleDeg;
  turnedDeg_ += step;
  const long long count = std::llround(turnedDeg_ / perDetentDeg_);
  const long long moved = count - count_;
  count_ = count;
  return static_cast<double>(moved);
}

const char* toString(ValueType t) {
  switch (t) {
    case ValueType::Unspecified: return "-";
    case ValueType::Real: return "real";
    case ValueType::Integer: return "integer";
    case ValueType::Boolean: return "boolean";
  }
  return "?";
}

namespace {

// A raw frame's byte order must be said: Simulink's TCP/IP blocks default to big-endian
// and a guessed default makes every value garbage without a word.
Result<ByteOrder> requiredByteOrder(const ParamNode& node) {
  const ParamNode* order = node.find("byte_order");
  if (order == nullptr)
    return node.error("byte_order is required for raw frames: 'big' (the default of Simulink's TCP/IP Send and "
                      "Receive blocks) or 'little', as the blocks are set");
  auto text = order->as<std::string>();
  if (!text) return std::unexpected(text.error());
  auto parsed = parseByteOrder(*text);
  if (!parsed) return order->error(parsed.error().message);
  return parsed;
}

Status parseTcpConfig(const ParamNode& node, TcpConfig& out) {
  if (!node.isMap()) return node.error("expected a map (bind, port, format, element, byte_order, seq_element, queue)");
  if (auto s = node.checkKeys({"bind", "port", "format", "element", "byte_order", "seq_element", "queue"}); !s) return s;
  out.where = node.where();
  auto bind = node.getOr<std::string>("bind", out.bind);
  auto port = node.getOr<int>("port", out.port);
  auto format = node.getOr<std::string>("format", "raw");
  auto element = node.getOr<std::string>("element", "double");
  auto seq = node.getOr<bool>("seq_element", false);
  auto queue = node.getOr<int>("queue", out.queue);
  for (const auto* r : {&bind, &format, &element})
    if (!*r) return std::unexpected(r->error());
  if (!port) return std::unexpected(port.error());
  if (!seq) return std::unexpected(seq.error());
  if (!queue) return std::unexpected(queue.error());
  if (*port < 0 || *port > 65535) return (*node.at("port"))->error("port must be within [0, 65535]");
  if (*format != "raw" && *format != "jsonl")
    return (*node.at("format"))->error("unknown format '" + *format + "' (raw, jsonl)");
  out.format = *format == "jsonl" ? WireFormat::JsonLines : WireFormat::Raw;
  auto type = parseElementType(*element);
  if (!type) return (*node.at("element"))->error(type.error().message);
  ByteOrder byteOrder = ByteOrder::Big;
  if (out.format == WireFormat::Raw || node.has("byte_order")) {
    auto order = requiredByteOrder(node);
    if (!order) return std::unexpected(order.error());
    byteOrder = *order;
  }
  if (*seq && *type == ElementType::Uint8)
    return (*node.at("seq_element"))->error("a uint8 element cannot carry sequence numbers; use int32 or double");
  if (*queue < 1 || *queue > 1 << 20) return (*node.at("queue"))->error("queue must be within [1, 1048576]");
  out.bind = *bind;
  out.port = *port;
  out.raw = {*type, byteOrder};
  out.seqElement = *seq;
  out.queue = *queue;
  return {};
}

// `type`, `range` and `unit` of a binding written as a map.
Status parseDeclaration(const ParamNode& node, ValueDeclaration& out) {
  auto type = node.getOr<std::string>("type", "");
  auto unit = node.getOr<std::string>("unit", "");
  if (!type) return std::unexpected(type.error());
  if (!unit) return std::unexpected(unit.error());
  out.unit = *unit;
  if (*type == "real") out.type = ValueType::Real;
  else if (*type == "integer") out.type = ValueType::Integer;
  else if (*type == "boolean") out.type = ValueType::Boolean;
  else if (!type->empty()) return node.at("type").value()->error("unknown type '" + *type + "' (real, integer, boolean)");
  if (out.type == ValueType::Boolean) out.min = 0, out.max = 1;
  if (const ParamNode* range = node.find("range")) {
    auto r = range->asNumbers(2);
    if (!r) return std::unexpected(r.error());
    if (!((*r)[0] <= (*r)[1])) return range->error("expected [min, max] with min <= max");
    out.min = (*r)[0];
    out.max = (*r)[1];
  }
  return {};
}

// `per_detent_deg` (required) and `wrap_deg` of a detents binding; refused on any other mode,
// where they would be silently meaningless.
Status parseDetents(const ParamNode& node, EventBinding& b) {
  if (b.mode != EventMode::Detents) {
    for (const char* key : {"per_detent_deg", "wrap_deg"})
      if (const ParamNode* n = node.find(key)) return n->error(std::string(key) + " needs mode: detents");
    return {};
  }
  auto per = node.get<double>("per_detent_deg");
  if (!per) return std::unexpected(per.error());
  if (!(*per > 0 && *per <= 360)) return (*node.at("per_detent_deg"))->error("per_detent_deg must be within (0, 360]");
  auto wrap = node.getOr<double>("wrap_deg", 0.0);
  if (!wrap) return std::unexpected(wrap.error());
  if (*wrap != 0 && !(*wrap >= *per && *wrap <= 3600))
    return (*node.at("wrap_deg"))->error("wrap_deg must be 0 (no wrap) or within [per_detent_deg, 3600]");
  b.perDetentDeg = *per;
  b.wrapDeg = *wrap;
  return {};
}

Result<EventBinding> parseEvent(const std::string& name, const ParamNode& node) {
  EventBinding b{name, {}, EventMode::Auto, {}, node.where()};
  if (node.isScalar()) {
    b.variable = node.scalarText();
  } else if (node.isMap()) {
    if (auto s = node.checkKeys({"variable", "mode", "type", "range", "unit", "per_detent_deg", "wrap_deg"}); !s)
      return std::unexpected(s.error());
    auto var = node.get<std::string>("variable");
    if (!var) return std::unexpected(var.error());
    b.variable = *var;
    auto mode = node.getOr<std::string>("mode", "auto");
    if (!mode) return std::unexpected(mode.error());
    if (*mode == "add") b.mode = EventMode::Add;
    else if (*mode == "set") b.mode = EventMode::Set;
    else if (*mode == "detents") b.mode = EventMode::Detents;
    else if (*mode != "auto") return (*node.at("mode"))->error("unknown mode '" + *mode + "' (add, set, detents, auto)");
    if (auto s = parseDeclaration(node, b.value); !s) return std::unexpected(s.error());
    if (auto s = parseDetents(node, b); !s) return std::unexpected(s.error());
  } else {
    return node.error("expected a variable name or {variable, mode}");
  }
  if (b.variable.empty()) return node.error("empty variable name");
  return b;
}

Result<StateBinding> parseState(const std::string& name, const ParamNode& node) {
  StateBinding b{name, {}, {}, node.where()};
  if (node.isMap()) {
    if (auto s = node.checkKeys({"variable", "type", "range", "unit"}); !s) return std::unexpected(s.error());
    auto var = node.get<std::string>("variable");
    if (!var) return std::unexpected(var.error());
    b.variable = *var;
    if (auto s = parseDeclaration(node, b.value); !s) return std::unexpected(s.error());
  } else if (node.isScalar()) {
    b.variable = node.scalarText();
  }
  if (b.variable.empty()) return node.error("expected a variable name or {variable, type, range, unit}");
  return b;
}

Status parseBindings(const ParamNode& section, BehaviorConfig& cfg) {
  if (const ParamNode* events = section.find("events")) {
    if (!events->isMap()) return events->error("expected a map of event name -> variable");
    for (const auto& [name, node] : events->members()) {
      auto b = parseEvent(name, node);
      if (!b) return std::unexpected(b.error());
      cfg.events.push_back(std::move(*b));
    }
  }
  if (const ParamNode* states = section.find("states")) {
    if (!states->isMap()) return states->error("expected a map of state name -> variable");
    for (const auto& [name, node] : states->members()) {
      auto b = parseState(name, node);
      if (!b) return std::unexpected(b.error());
      cfg.states.push_back(std::move(*b));
    }
  }
  return {};
}

std::string rangeOf(const ValueDeclaration& d) {
  char text[64];
  std::snprintf(text, sizeof text, "[%g, %g]", d.min.value_or(-INFINITY), d.max.value_or(INFINITY));
  return text;
}

// Why a raw element of `type` cannot carry a declared value (empty: it can); uint8 and
// int32 carry whole numbers only.
std::string carries(ElementType type, const ValueDeclaration& d, bool counter) {
  double lo = -1e308, hi = 1e308;
  if (type == ElementType::Uint8) lo = 0, hi = 255;
  if (type == ElementType::Int32) lo = -2147483648.0, hi = 2147483647.0;
  if (type != ElementType::Uint8 && type != ElementType::Int32) return {};
  const std::string name = type == ElementType::Uint8 ? "uint8 (0..255)" : "int32";
  if (counter && type == ElementType::Uint8)
    return "a press counter grows with every press and a uint8 element stops at 255";
  if (d.type == ValueType::Real) return "a real value does not fit the whole numbers of " + name;
  if ((d.min && *d.min < lo) || (d.max && *d.max > hi))
    return "the range " + rangeOf(d) + " does not fit " + name;
  return {};
}

// Refuses a raw element type that cannot carry a declared value (a blank digit -1, a
// 300 degree knob or 6000 rpm in uint8), naming the binding.
Status checkElementType(const BehaviorConfig& cfg) {
  if (cfg.tcp.format != WireFormat::Raw) return {};
  const ElementType type = cfg.tcp.raw.type;
  for (const EventBinding& e : cfg.events)
    if (const std::string why = carries(type, e.value, e.mode != EventMode::Set); !why.empty())
      return fail(ErrorCode::InvalidArgument, e.where + ": " + why + "; use a wider `tcp.element` (int32 or double)");
  for (const StateBinding& st : cfg.states)
    if (const std::string why = carries(type, st.value, false); !why.empty())
      return fail(ErrorCode::InvalidArgument, st.where + ": " + why + "; use a wider `tcp.element` (int32 or double)");
  return {};
}

Status parseTiming(const ParamNode& section, BehaviorConfig& cfg) {
  auto step = section.getOr<double>("step", 0.01);
  if (!step) return std::unexpected(step.error());
  if (!(*step >= 1e-4 && *step <= 1.0)) return (*section.at("step"))->error("step must be within [0.0001, 1] s");
  cfg.step = *step;
  auto catchUp = section.getOr<int>("catch_up_steps", 10);
  if (!catchUp) return std::unexpected(catchUp.error());
  if (*catchUp < 0 || *catchUp > 10000) return (*section.at("catch_up_steps"))->error("must be within [0, 10000]");
  cfg.catchUpSteps = *catchUp;
  return {};
}

Status parseModel(const ParamNode& section, BehaviorConfig& cfg) {
  if (cfg.kind == "fmu" || section.has("fmu")) {
    auto fmuNode = section.at("fmu");
    if (!fmuNode) return std::unexpected(fmuNode.error());
    auto fmu = (*fmuNode)->as<std::string>();
    if (!fmu) return std::unexpected(fmu.error());
    auto resolved = resolveFmuPath(*fmu, section.file());
    if (!resolved) return (*fmuNode)->error(resolved.error().message, ErrorCode::NotFound);
    cfg.fmuPath = *resolved;
  }
  if (const ParamNode* tcp = section.find("tcp")) return parseTcpConfig(*tcp, cfg.tcp);
  cfg.tcp.where = section.where() + ".tcp";
  if (cfg.kind == "tcp")
    return section.error("a tcp behaviour needs `tcp:` with at least `byte_order` (big, the Simulink blocks' "
                         "default, or little)");
  return {};
}

Status parseInjectedFault(const ParamNode& section, BehaviorConfig& cfg) {
  const ParamNode* node = section.find("inject_fault");
  if (node == nullptr) return {};
  if (cfg.kind != "fmu") return node->error("faults are injected into an FMU run here (kind: fmu)");
  if (auto s = node->checkKeys({"step", "at_s"}); !s) return s;
  auto step = node->get<std::string>("step");
  if (!step) return std::unexpected(step.error());
  using Kind = InjectedStepFault::Kind;
  const std::pair<const char*, Kind> kinds[] = {{"error", Kind::Error}, {"discard", Kind::Discard}, {"crash", Kind::Crash}};
  for (const auto& [name, kind] : kinds)
    if (*step == name) cfg.fault.kind = kind;
  if (cfg.fault.kind == Kind::None) return (*node->at("step"))->error("expected error, discard or crash");
  auto at = node->getOr<double>("at_s", 0.0);
  if (!at) return std::unexpected(at.error());
  if (!(*at >= 0 && *at < 1e9)) return (*node->at("at_s"))->error("must be a time >= 0 s");
  cfg.fault.atS = *at;
  return {};
}

}  // namespace

const char* toString(InjectedStepFault::Kind kind) {
  switch (kind) {
    case InjectedStepFault::Kind::None: return "none";
    case InjectedStepFault::Kind::Error: return "error";
    case InjectedStepFault::Kind::Discard: return "discard";
    case InjectedStepFault::Kind::Crash: return "crash";
  }
  return "?";
}

Result<BehaviorConfig> parseBehaviorConfig(const ParamNode& section) {
  if (!section.isMap()) return section.error("expected a map (kind, fmu, step, events, states)");
  if (auto s = section.checkKeys({"kind", "fmu", "step", "catch_up_steps", "events", "states", "tcp", "inject_fault"}); !s)
    return std::unexpected(s.error());
  BehaviorConfig cfg;
  cfg.where = section.where();
  auto kind = section.getOr<std::string>("kind", "fmu");
  if (!kind) return std::unexpected(kind.error());
  cfg.kind = *kind;
  if (cfg.kind != "fmu" && cfg.kind != "tcp")
    return (*section.at("kind"))->error("unknown behavior kind '" + cfg.kind + "' (known: fmu, tcp)");
  if (auto s = parseModel(section, cfg); !s) return std::unexpected(s.error());
  if (auto s = parseTiming(section, cfg); !s) return std::unexpected(s.error());
  if (auto s = parseBindings(section, cfg); !s) return std::unexpected(s.error());
  if (auto s = parseInjectedFault(section, cfg); !s) return std::unexpected(s.error());
  if (section.has("tcp"))
    if (auto s = checkElementType(cfg); !s) return std::unexpected(s.error());
  return cfg;
}

}  // namespace imp::behavior
