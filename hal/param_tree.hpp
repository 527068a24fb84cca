#pragma once
// A configuration tree with its origin (file, line, key path) on every node, so
// every consumer can reject bad input with a message that names file and key.
// The YAML loader in runtime/core builds it; backends read it through here,
// which keeps yaml-cpp out of the HAL and out of every driver.
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hal/result.hpp"

namespace imp {

class ParamNode {
 public:
  enum class Kind { Null, Scalar, List, Map };

  ParamNode() = default;
  static ParamNode scalar(std::string value, std::string file, int line, std::string path);
  static ParamNode list(std::string file, int line, std::string path);
  static ParamNode map(std::string file, int line, std::string path);
  static ParamNode null(std::string file, int line, std::string path);

  Kind kind() const { return kind_; }
  bool isNull() const { return kind_ == Kind::Null; }
  bool isScalar() const { return kind_ == Kind::Scalar; }
  bool isList() const { return kind_ == Kind::List; }
  bool isMap() const { return kind_ == Kind::Map; }

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& path() const { return path_; }
  // "config/sim/rig.yaml:7: devices.camera.fps" - the prefix of every error about this node.
  std::string where() const;
  // An error about this node: "<where>: <message>".
  std::unexpected<Error> error(const std::string& message,
                               ErrorCode code = ErrorCode::InvalidArgument) const;

  // Map access.
  const ParamNode* find(std::string_view key) const;
  bool has(std::string_view key) const { return find(key) != nullptr; }
  Result<const ParamNode*> at(std::string_view key) const;
  // Nested maps: atPath({"rig", "devices"}).
  Result<const ParamNode*> atPath(std::initializer_list<std::string_view> keys) const;
  const std::vector<std::pair<std::string, ParamNode>>& members() const { return members_; }
  // Rejects keys outside `allowed` so that a typo in a config file is an error, not a silent default.
  Status checkKeys(std::initializer_list<std::string_view> allowed) const;

  // List access.
  const std::vector<ParamNode>& items() const { return items_; }
  std::size_t size() const { return kind_ == Kind::Map ? members_.size() : items_.size(); }

  // Typed scalar access: T is bool, int, std::int64_t, double or std::string.
  template <class T>
  Result<T> as() const;
  template <class T>
  Result<T> get(std::string_view key) const {
    auto node = at(key);
    if (!node) return std::unexpected(node.error());
    return (*node)->as<T>();
  }
  template <class T>
  Result<T> getOr(std::string_view key, T fallback) const {
    const ParamNode* node = find(key);
    if (node == nullptr || node->isNull()) return fallback;
    return node->as<T>();
  }
  // A list of numbers, optionally of a required length (0 = any).
  Result<std::vector<double>> asNumbers(std::size_t requiredLength = 0) const;

  // Building (used by the loader and by tests).
  ParamNode& add(std::string key, ParamNode value);
  // Replaces the member `key` (or adds it): overrides from the command line or a control request.
  ParamNode& set(const std::string& key, ParamNode value);
  ParamNode& push(ParamNode value);
  const std::string& scalarText() const { return scalar_; }

 private:
  Kind kind_ = Kind::Null;
  std::string scalar_;
  std::vector<ParamNode> items_;
  std::vector<std::pair<std::string, ParamNode>> members_;
  std::string file_;
  int line_ = 0;
  std::string path_;
};

template <>
Result<bool> ParamNode::as<bool>() const;
template <>
Result<int> ParamNode::as<int>() const;
template <>
Result<std::int64_t> ParamNode::as<std::int64_t>() const;
template <>
Result<double> ParamNode::as<double>() const;
template <>
Result<std::string> ParamNode::as<std::string>() const;

}  // namespace imp
