#include "runtime/core/yaml_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <vector>

#include "runtime/core/config_files.hpp"

namespace imp::config {
namespace {

constexpr int kMaxIncludeDepth = 16;
// Values after aliases are expanded: an alias copies its anchor's whole value, so nine
// levels of nine aliases (a "billion laughs" of a few hundred bytes) asked for 387 million
// nodes. No config of ours has a hundredth of this; nesting past kMaxYamlDepth is refused
// as well (yaml-cpp stops at its own, deeper limit).
constexpr std::size_t kMaxYamlValues = 1'000'000;
constexpr int kMaxYamlDepth = 200;

// The values of `node` once its aliases are expanded, counted up to just past
// kMaxYamlValues: counted before converting, which costs far more a value (a path each).
std::size_t countValues(const YAML::Node& node, std::size_t counted, int depth) {
  if (++counted > kMaxYamlValues || depth > kMaxYamlDepth) return counted;
  if (!node.IsSequence() && !node.IsMap()) return counted;
  for (const auto& child : node) {
    counted = countValues(node.IsMap() ? child.second : child, counted, depth + 1);
    if (counted > kMaxYamlValues) break;
  }
  return counted;
}

struct Converter {
  std::vector<std::string> includeStack;
  std::size_t values = 0;
  int depth = 0;

  Result<ParamNode> convert(const YAML::Node& node, const std::string& file, const std::string& path) {
    if (depth >= kMaxYamlDepth)
      return fail(ErrorCode::InvalidArgument, file + ":" + std::to_string(node.Mark().line + 1) + ": nested deeper than " +
                                                  std::to_string(kMaxYamlDepth) + " levels");
    ++depth;
    auto converted = convertNode(node, file, path);
    --depth;
    return converted;
  }

  // A file's values, its includes' added, within kMaxYamlValues: checked before converting.
  Status budget(const YAML::Node& root, const std::string& file) {
    values += countValues(root, 0, 0);
    if (values <= kMaxYamlValues) return {};
    return fail(ErrorCode::InvalidArgument, file + ": more than " + std::to_string(kMaxYamlValues) +
                                                " values once its aliases are expanded (an alias bomb?)");
  }

  Result<ParamNode> convertNode(const YAML::Node& node, const std::string& file, const std::string& path) {
    const int line = node.Mark().line + 1;
    if (node.Tag() == "!include") return include(node, file, line, path);
    switch (node.Type()) {
      case YAML::NodeType::Null:
      case YAML::NodeType::Undefined:
        return ParamNode::null(file, line, path);
      case YAML::NodeType::Scalar:
        return ParamNode::scalar(node.Scalar(), file, line, path);
      case YAML::NodeType::Sequence: {
        ParamNode list = ParamNode::list(file, line, path);
        for (std::size_t i = 0; i < node.size(); ++i) {
          auto item = convert(node[i], file, path + "[" + std::to_string(i) + "]");
          if (!item) return item;
          list.push(std::move(*item));
        }
        return list;
      }
      case YAML::NodeType::Map: {
        ParamNode map = ParamNode::map(file, line, path);
        for (const auto& kv : node) {
          // `? [a, b]: 1` and `{[1]: 2}` are YAML; as<std::string>() throws on them (found by fuzzing).
          if (!kv.first.IsScalar())
            return fail(ErrorCode::InvalidArgument, file + ":" + std::to_string(kv.first.Mark().line + 1) +
                                                        ": a key must be a plain name, not a list or a map");
          const std::string key = kv.first.Scalar();
          if (map.has(key))
            return fail(ErrorCode::InvalidArgument, file + ":" +
                                                        std::to_string(kv.first.Mark().line + 1) +
                                                        ": duplicate key '" + key + "'");
          auto value = convert(kv.second, file, path.empty() ? key : path + "." + key);
          if (!value) return value;
          map.add(key, std::move(*value));
        }
        return map;
      }
    }
    return fail(ErrorCode::Internal, file + ": unexpected YAML node");
  }

  Result<ParamNode> include(const YAML::Node& node, const std::string& file, int line,
                            const std::string& path) {
    const std::string where = file + ":" + std::to_string(line) + ": " + path;
    if (!node.IsScalar()) return fail(ErrorCode::InvalidArgument, where + ": !include needs a path");
    if (includeStack.size() >= kMaxIncludeDepth)
      return fail(ErrorCode::InvalidArgument, where + ": !include nested too deeply (a cycle?)");
    const std::string target = resolveRelative(file, node.Scalar());
    for (const auto& open : includeStack)
      if (open == target)
        return fail(ErrorCode::InvalidArgument, where + ": !include cycle through " + target);
    auto loaded = load(target, path);
    if (!loaded) return withContext(loaded.error(), where + ": in !include: ");
    return loaded;
  }

  Result<ParamNode> load(const std::string& file, const std::string& path) {
    auto text = readTextFile(file);
    if (!text) return std::unexpected(text.error());
    YAML::Node root;
    try {
      root = YAML::Load(*text);
    } catch (const YAML::Exception& e) {
      return fail(ErrorCode::InvalidArgument, file + ":" + std::to_string(e.mark.line + 1) + ":" +
                                                  std::to_string(e.mark.column + 1) +
                                                  ": YAML syntax error: " + e.msg);
    }
    if (auto s = budget(root, file); !s) return std::unexpected(s.error());
    includeStack.push_back(file);
    auto converted = convert(root, file, path);
    includeStack.pop_back();
    return converted;
  }
};

}  // namespace

Result<ParamNode> loadYaml(const std::string& path) { return Converter{}.load(path, ""); }

Result<ParamNode> parseYaml(const std::string& text, const std::string& fileLabel) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return fail(ErrorCode::InvalidArgument,
                fileLabel + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  Converter converter{{fileLabel}};
  if (auto s = converter.budget(root, fileLabel); !s) return std::unexpected(s.error());
  return converter.convert(root, fileLabel, "");
}

}  // namespace imp::config
