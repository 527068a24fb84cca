#include "hal/param_tree.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace imp {

ParamNode ParamNode::scalar(std::string value, std::string file, int line, std::string path) {
  ParamNode n;
  n.kind_ = Kind::Scalar;
  n.scalar_ = std::move(value);
  n.file_ = std::move(file);
  n.line_ = line;
  n.path_ = std::move(path);
  return n;
}

ParamNode ParamNode::list(std::string file, int line, std::string path) {
  ParamNode n = scalar({}, std::move(file), line, std::move(path));
  n.kind_ = Kind::List;
  return n;
}

ParamNode ParamNode::map(std::string file, int line, std::string path) {
  ParamNode n = scalar({}, std::move(file), line, std::move(path));
  n.kind_ = Kind::Map;
  return n;
}

ParamNode ParamNode::null(std::string file, int line, std::string path) {
  ParamNode n = scalar({}, std::move(file), line, std::move(path));
  n.kind_ = Kind::Null;
  return n;
}

std::string ParamNode::where() const {
  // Built with append(): GCC 12 warns (-Wrestrict, a false positive) on operator+ here.
  std::string w;
  w.append(file_.empty() ? "<config>" : file_);
  if (line_ > 0) w.append(":").append(std::to_string(line_));
  if (!path_.empty()) w.append(": ").append(path_);
  return w;
}

std::unexpected<Error> ParamNode::error(const std::string& message, ErrorCode code) const {
  return fail(code, where() + ": " + message);
}

const ParamNode* ParamNode::find(std::string_view key) const {
  if (kind_ != Kind::Map) return nullptr;
  for (const auto& [k, v] : members_)
    if (k == key) return &v;
  return nullptr;
}

Result<const ParamNode*> ParamNode::at(std::string_view key) const {
  if (kind_ != Kind::Map) return error("expected a map with key '" + std::string(key) + "'");
  if (const ParamNode* n = find(key)) return n;
  return error("missing required key '" + std::string(key) + "'", ErrorCode::NotFound);
}

Result<const ParamNode*> ParamNode::atPath(std::initializer_list<std::string_view> keys) const {
  const ParamNode* node = this;
  for (auto key : keys) {
    auto next = node->at(key);
    if (!next) return next;
    node = *next;
  }
  return node;
}

Status ParamNode::checkKeys(std::initializer_list<std::string_view> allowed) const {
  if (kind_ == Kind::Null) return {};  // an empty section: every key takes its default
  if (kind_ != Kind::Map) {
    std::string list;
    for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    return error(std::string("expected a map (keys: ") + list + "), not " + (kind_ == Kind::List ? "a list" : "a value"));
  }
  for (const auto& [k, v] : members_) {
    bool known = false;
    for (auto a : allowed) known = known || (a == k);
    if (known) continue;
    std::string list;
    for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    return v.error("unknown key '" + k + "' (expected one of: " + list + ")");
  }
  return {};
}

namespace {

template <class Int>
Result<Int> parseInteger(const ParamNode& n) {
  if (!n.isScalar()) return n.error("expected an integer");
  const std::string& s = n.scalarText();
  Int value{};
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size())
    return n.error("expected an integer, got '" + s + "'");
  return value;
}

}  // namespace

template <>
Result<bool> ParamNode::as<bool>() const {
  if (isScalar()) {
    if (scalar_ == "true" || scalar_ == "yes" || scalar_ == "on") return true;
    if (scalar_ == "false" || scalar_ == "no" || scalar_ == "off") return false;
  }
  return error("expected true or false, got '" + scalar_ + "'");
}

template <>
Result<int> ParamNode::as<int>() const {
  return parseInteger<int>(*this);
}

template <>
Result<std::int64_t> ParamNode::as<std::int64_t>() const {
  return parseInteger<std::int64_t>(*this);
}

template <>
Result<double> ParamNode::as<double>() const {
  if (!isScalar()) return error("expected a number");
  double value = 0;
  auto [end, ec] = std::from_chars(scalar_.data(), scalar_.data() + scalar_.size(), value);
  if (ec != std::errc() || end != scalar_.data() + scalar_.size() || !std::isfinite(value))
    return error("expected a number, got '" + scalar_ + "'");
  return value;
}

template <>
Result<std::string> ParamNode::as<std::string>() const {
  if (!isScalar()) return error("expected a text value");
  return scalar_;
}

Result<std::vector<double>> ParamNode::asNumbers(std::size_t requiredLength) const {
  if (!isList()) return error("expected a list of numbers");
  if (requiredLength != 0 && items_.size() != requiredLength)
    return error("expected " + std::to_string(requiredLength) + " numbers, got " +
                 std::to_string(items_.size()));
  std::vector<double> out;
  out.reserve(items_.size());
  for (const auto& item : items_) {
    auto v = item.as<double>();
    if (!v) return std::unexpected(v.error());
    out.push_back(*v);
  }
  return out;
}

ParamNode& ParamNode::add(std::string key, ParamNode value) {
  members_.emplace_back(std::move(key), std::move(value));
  return members_.back().second;
}

ParamNode& ParamNode::set(const std::string& key, ParamNode value) {
  for (auto& [k, v] : members_)
    if (k == key) return v = std::move(value);
  return add(key, std::move(value));
}

ParamNode& ParamNode::push(ParamNode value) {
  items_.push_back(std::move(value));
  return items_.back();
}

}  // namespace imp
