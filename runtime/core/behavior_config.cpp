#include "runtime/core/behavior_config.hpp"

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

namespace {

Status parseTcpConfig(const ParamNode& node, TcpConfig& out) {
  if (!node.isMap()) return node.error("expected a map (bind, port, format, element, byte_order, seq_element, queue)");
  if (auto s = node.checkKeys({"bind", "port", "format", "element", "byte_order", "seq_element", "queue"}); !s) return s;
  out.where = node.where();
  auto bind = node.getOr<std::string>("bind", out.bind);
  auto port = node.getOr<int>("port", out.port);
  auto format = node.getOr<std::string>("format", "raw");
  auto element = node.getOr<std::string>("element", "double");
  auto order = node.getOr<std::string>("byte_order", "little");
  auto seq = node.getOr<bool>("seq_element", false);
  auto queue = node.getOr<int>("queue", out.queue);
  for (const auto* r : {&bind, &format, &element, &order})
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
  auto byteOrder = parseByteOrder(*order);
  if (!byteOrder) return (*node.at("byte_order"))->error(byteOrder.error().message);
  if (*seq && *type == ElementType::Uint8)
    return (*node.at("seq_element"))->error("a uint8 element cannot carry sequence numbers; use int32 or double");
  if (*queue < 1 || *queue > 1 << 20) return (*node.at("queue"))->error("queue must be within [1, 1048576]");
  out.bind = *bind;
  out.port = *port;
  out.raw = {*type, *byteOrder};
  out.seqElement = *seq;
  out.queue = *queue;
  return {};
}

}  // namespace

Result<BehaviorConfig> parseBehaviorConfig(const ParamNode& section) {
  if (!section.isMap()) return section.error("expected a map (kind, fmu, step, events, states)");
  if (auto s = section.checkKeys({"kind", "fmu", "step", "catch_up_steps", "events", "states", "tcp"}); !s)
    return std::unexpected(s.error());
  BehaviorConfig cfg;
  cfg.where = section.where();
  auto kind = section.getOr<std::string>("kind", "fmu");
  if (!kind) return std::unexpected(kind.error());
  cfg.kind = *kind;
  if (cfg.kind != "fmu" && cfg.kind != "tcp")
    return (*section.at("kind"))->error("unknown behavior kind '" + cfg.kind + "' (known: fmu, tcp)");

  if (cfg.kind == "fmu" || section.has("fmu")) {
    auto fmuNode = section.at("fmu");
    if (!fmuNode) return std::unexpected(fmuNode.error());
    auto fmu = (*fmuNode)->as<std::string>();
    if (!fmu) return std::unexpected(fmu.error());
    auto resolved = resolveFmuPath(*fmu, section.file());
    if (!resolved) return (*fmuNode)->error(resolved.error().message, ErrorCode::NotFound);
    cfg.fmuPath = *resolved;
  }
  if (const ParamNode* tcp = section.find("tcp")) {
    if (auto s = parseTcpConfig(*tcp, cfg.tcp); !s) return std::unexpected(s.error());
  } else {
    cfg.tcp.where = section.where() + ".tcp";
  }

  auto step = section.getOr<double>("step", 0.01);
  if (!step) return std::unexpected(step.error());
  if (!(*step >= 1e-4 && *step <= 1.0)) return (*section.at("step"))->error("step must be within [0.0001, 1] s");
  cfg.step = *step;
  auto catchUp = section.getOr<int>("catch_up_steps", 10);
  if (!catchUp) return std::unexpected(catchUp.error());
  if (*catchUp < 0 || *catchUp > 10000) return (*section.at("catch_up_steps"))->error("must be within [0, 10000]");
  cfg.catchUpSteps = *catchUp;

  if (const ParamNode* events = section.find("events")) {
    if (!events->isMap()) return events->error("expected a map of event name -> variable");
    for (const auto& [name, node] : events->members()) {
      EventBinding b{name, {}, EventMode::Auto, node.where()};
      if (node.isScalar()) {
        b.variable = node.scalarText();
      } else if (node.isMap()) {
        if (auto s = node.checkKeys({"variable", "mode"}); !s) return std::unexpected(s.error());
        auto var = node.get<std::string>("variable");
        if (!var) return std::unexpected(var.error());
        b.variable = *var;
        auto mode = node.getOr<std::string>("mode", "auto");
        if (!mode) return std::unexpected(mode.error());
        if (*mode == "add") b.mode = EventMode::Add;
        else if (*mode == "set") b.mode = EventMode::Set;
        else if (*mode != "auto") return (*node.at("mode"))->error("unknown mode '" + *mode + "' (add, set, auto)");
      } else {
        return node.error("expected a variable name or {variable, mode}");
      }
      if (b.variable.empty()) return node.error("empty variable name");
      cfg.events.push_back(std::move(b));
    }
  }
  if (const ParamNode* states = section.find("states")) {
    if (!states->isMap()) return states->error("expected a map of state name -> variable");
    for (const auto& [name, node] : states->members()) {
      if (!node.isScalar() || node.scalarText().empty()) return node.error("expected a variable name");
      cfg.states.push_back({name, node.scalarText(), node.where()});
    }
  }
  return cfg;
}

}  // namespace imp::behavior
