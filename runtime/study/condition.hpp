#pragma once
// A task's success condition (the study file's `success:`): a small expression over the
// product model's state names, checked on every new model state while the task runs.
//
//   mode == "cooking" and function == "grill" and timer >= 320
//   not (mode == "idle") or (power_w != 0 and lamp)
//
// Operands: numbers (-12.5), identifiers (state names; letters, digits, _ . [ ]) and
// "quoted labels", which resolve through the study's state_labels of the state on the
// other side of the comparison (an unknown label, or a label compared with anything but
// a labelled state, is a parse error naming it). Comparisons == != < <= > >=; a bare
// identifier is true when its value is not 0. `not` binds tighter than `and`, `and`
// tighter than `or`; parentheses group. Parse errors give the column (from 1). Nesting
// (parentheses, `not`s, the terms of an and/or chain) is refused past kMaxConditionDepth.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hal/result.hpp"

namespace imp::study {

// state name -> (integer value -> label), the study file's `state_labels`.
using StateLabels = std::map<std::string, std::map<std::int64_t, std::string>, std::less<>>;

// Far beyond any task's condition, far below what the recursive parser, evaluation and
// destruction of the tree can take on a thread's stack.
constexpr int kMaxConditionDepth = 200;

class Condition {
 public:
  // A state's current value; nullopt when the model has no state of that name.
  using Lookup = std::function<std::optional<double>(std::string_view name)>;

  Condition() = default;
  static Result<Condition> parse(std::string_view text, const StateLabels& labels = {});

  // An unknown state is an error naming it, not false: a condition that can never hold
  // because of a typo must not look like a participant who failed.
  Result<bool> evaluate(const Lookup& lookup) const;
  // The state names it reads, each once, in order of first use: checked against the
  // model's states when a session starts.
  const std::vector<std::string>& variables() const { return variables_; }
  const std::string& text() const { return text_; }
  bool empty() const { return root_ == nullptr; }

  struct Node;

 private:
  std::shared_ptr<const Node> root_;
  std::vector<std::string> variables_;
  std::string text_;
};

}  // namespace imp::study
