#include "runtime/study/condition.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace imp::study {

struct Condition::Node {
  enum class Kind { Or, And, Not, Compare, Truthy } kind = Kind::Compare;
  enum class Op { Eq, Ne, Lt, Le, Gt, Ge } op = Op::Eq;
  std::shared_ptr<const Node> a, b;  // Or/And: a, b; Not: a
  int depth = 1;                      // of the tree below and with this node
  // Compare: left and right operands; Truthy: left, a state.
  struct Operand {
    std::string state;  // empty: a number
    double number = 0;
  } left, right;
};

namespace {

using Node = Condition::Node;
using NodePtr = std::shared_ptr<const Node>;

struct Token {
  enum class Kind { End, Number, Identifier, Label, Op, LParen, RParen, And, Or, Not } kind = Kind::End;
  std::string text;
  double number = 0;
  std::size_t column = 1;  // from 1
};

bool identifierChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.' || c == '[' || c == ']';
}

std::unexpected<Error> columnError(std::size_t column, const std::string& message) {
  return fail(ErrorCode::InvalidArgument, "column " + std::to_string(column) + ": " + message);
}

Result<Token> numberToken(std::string_view text, std::size_t i) {
  std::size_t end = i + 1;
  while (end < text.size() && (std::isdigit(static_cast<unsigned char>(text[end])) != 0 || text[end] == '.' ||
                               text[end] == 'e' || text[end] == 'E' ||
                               ((text[end] == '-' || text[end] == '+') && (text[end - 1] == 'e' || text[end - 1] == 'E'))))
    ++end;
  Token t{Token::Kind::Number, std::string(text.substr(i, end - i)), 0, i + 1};
  const auto [ptr, ec] = std::from_chars(text.data() + i, text.data() + end, t.number);
  if (ec != std::errc() || ptr != text.data() + end || !std::isfinite(t.number))
    return columnError(i + 1, "'" + t.text + "' is not a number");
  return t;
}

Result<Token> operatorToken(std::string_view text, std::size_t i) {
  const std::string_view two = text.substr(i, 2);
  for (const char* op : {"==", "!=", "<=", ">="})
    if (two == op) return Token{Token::Kind::Op, op, 0, i + 1};
  if (text[i] == '<' || text[i] == '>') return Token{Token::Kind::Op, std::string(1, text[i]), 0, i + 1};
  if (text[i] == '=') return columnError(i + 1, "'=' is not a comparison: write '=='");
  return columnError(i + 1, std::string("unexpected '") + text[i] + "'");
}

Result<std::vector<Token>> tokenize(std::string_view text) {
  std::vector<Token> tokens;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c)) != 0) {
      ++i;
    } else if (c == '(' || c == ')') {
      tokens.push_back({c == '(' ? Token::Kind::LParen : Token::Kind::RParen, std::string(1, c), 0, i + 1});
      ++i;
    } else if (c == '"') {
      const std::size_t close = text.find('"', i + 1);
      if (close == std::string_view::npos) return columnError(i + 1, "unterminated label (a \" without its end)");
      tokens.push_back({Token::Kind::Label, std::string(text.substr(i + 1, close - i - 1)), 0, i + 1});
      i = close + 1;
    } else if (std::isdigit(static_cast<unsigned char>(c)) != 0 ||
               ((c == '-' || c == '.') && i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i + 1])) != 0)) {
      auto t = numberToken(text, i);
      if (!t) return std::unexpected(t.error());
      i += t->text.size();
      tokens.push_back(std::move(*t));
    } else if (identifierChar(c)) {
      std::size_t end = i;
      while (end < text.size() && identifierChar(text[end])) ++end;
      Token t{Token::Kind::Identifier, std::string(text.substr(i, end - i)), 0, i + 1};
      if (t.text == "and") t.kind = Token::Kind::And;
      if (t.text == "or") t.kind = Token::Kind::Or;
      if (t.text == "not") t.kind = Token::Kind::Not;
      tokens.push_back(std::move(t));
      i = end;
    } else {
      auto t = operatorToken(text, i);
      if (!t) return std::unexpected(t.error());
      i += t->text.size();
      tokens.push_back(std::move(*t));
    }
  }
  tokens.push_back({Token::Kind::End, "", 0, text.size() + 1});
  return tokens;
}

// Recursive descent, one function per precedence level: or < and < not < comparison.
// Nesting - parentheses, `not`s and the chain of and/or, each a level of the tree that
// evaluation and destruction recurse through - is bounded by kMaxConditionDepth: a
// condition nested 20 000 '(' deep overflowed the stack (issue 30).
class Parser {
 public:
  Parser(std::vector<Token> tokens, const StateLabels& labels) : tokens_(std::move(tokens)), labels_(labels) {}

  Result<NodePtr> parseAll() {
    auto root = parseOr();
    if (!root) return root;
    if (peek().kind != Token::Kind::End) return columnError(peek().column, "unexpected '" + peek().text + "'");
    return root;
  }
  std::vector<std::string> variables;

 private:
  const Token& peek() const { return tokens_[pos_]; }
  const Token& next() { return tokens_[std::min(pos_++, tokens_.size() - 1)]; }

  Result<NodePtr> parseBinary(Token::Kind kind, Result<NodePtr> (Parser::*operand)()) {
    auto left = (this->*operand)();
    if (!left) return left;
    while (peek().kind == kind) {
      const Token op = next();
      auto right = (this->*operand)();
      if (!right) return right;
      auto n = std::make_shared<Node>();
      n->kind = kind == Token::Kind::Or ? Node::Kind::Or : Node::Kind::And;
      n->a = *left;
      n->b = *right;
      n->depth = 1 + std::max((*left)->depth, (*right)->depth);
      if (n->depth > kMaxConditionDepth) return tooDeep(op.column);
      left = n;
    }
    return left;
  }
  static std::unexpected<Error> tooDeep(std::size_t column) {
    return columnError(column, "nested deeper than " + std::to_string(kMaxConditionDepth) +
                                   " levels (parentheses, 'not' and the terms of and/or chains)");
  }
  // Entered for each '(' and `not`, left when its operand is parsed.
  struct Nesting {
    explicit Nesting(int& d) : depth(++d) {}
    ~Nesting() { --depth; }
    int& depth;
  };
  Result<NodePtr> parseOr() { return parseBinary(Token::Kind::Or, &Parser::parseAnd); }
  Result<NodePtr> parseAnd() { return parseBinary(Token::Kind::And, &Parser::parseNot); }

  Result<NodePtr> parseNot() {
    if (peek().kind != Token::Kind::Not && peek().kind != Token::Kind::LParen) return parseComparison();
    const Nesting nesting(nesting_);
    if (nesting_ > kMaxConditionDepth) return tooDeep(peek().column);
    if (peek().kind == Token::Kind::Not) {
      next();
      auto inner = parseNot();
      if (!inner) return inner;
      auto n = std::make_shared<Node>();
      n->kind = Node::Kind::Not;
      n->a = *inner;
      n->depth = 1 + (*inner)->depth;
      if (n->depth > kMaxConditionDepth) return tooDeep(peek().column);
      return NodePtr(n);
    }
    const Token open = next();
    auto inner = parseOr();
    if (!inner) return inner;
    if (peek().kind != Token::Kind::RParen)
      return columnError(peek().column, "expected ')' to close the '(' at column " + std::to_string(open.column));
    next();
    return inner;
  }

  Result<NodePtr> parseComparison();
  void noteVariable(const std::string& name) {
    if (std::find(variables.begin(), variables.end(), name) == variables.end()) variables.push_back(name);
  }
  Result<Node::Operand> resolve(const Token& operand, const Token& other) const;

  std::vector<Token> tokens_;
  const StateLabels& labels_;
  std::size_t pos_ = 0;
  int nesting_ = 0;  // '(' and `not` open around the token at pos_
};

bool isOperand(const Token& t) {
  return t.kind == Token::Kind::Number || t.kind == Token::Kind::Identifier || t.kind == Token::Kind::Label;
}

Node::Op opOf(const std::string& text) {
  if (text == "!=") return Node::Op::Ne;
  if (text == "<") return Node::Op::Lt;
  if (text == "<=") return Node::Op::Le;
  if (text == ">") return Node::Op::Gt;
  if (text == ">=") return Node::Op::Ge;
  return Node::Op::Eq;
}

// A label becomes the number its state's labels give it; `other` is the operand compared with it.
Result<Node::Operand> Parser::resolve(const Token& operand, const Token& other) const {
  if (operand.kind == Token::Kind::Number) return Node::Operand{"", operand.number};
  if (operand.kind == Token::Kind::Identifier) return Node::Operand{operand.text, 0};
  if (other.kind != Token::Kind::Identifier)
    return columnError(operand.column, "label \"" + operand.text + "\" must be compared with a state that has labels");
  const auto labels = labels_.find(other.text);
  if (labels == labels_.end())
    return columnError(operand.column, "label \"" + operand.text + "\": state '" + other.text +
                                           "' has no state_labels");
  std::string known;
  for (const auto& [value, name] : labels->second) {
    if (name == operand.text) return Node::Operand{"", static_cast<double>(value)};
    known += (known.empty() ? "" : ", ") + name;
  }
  return columnError(operand.column, "unknown label \"" + operand.text + "\" of '" + other.text + "' (" + known + ")");
}

Result<NodePtr> Parser::parseComparison() {
  const Token left = next();
  if (!isOperand(left))
    return columnError(left.column, left.kind == Token::Kind::End ? "expected a comparison at the end"
                                                                  : "expected a state, number or label, not '" + left.text + "'");
  auto n = std::make_shared<Node>();
  if (peek().kind != Token::Kind::Op) {
    if (left.kind != Token::Kind::Identifier)
      return columnError(left.column, "'" + left.text + "' alone is not a condition: compare it (==, <, ...)");
    n->kind = Node::Kind::Truthy;
    n->left = {left.text, 0};
    noteVariable(left.text);
    return NodePtr(n);
  }
  const Token op = next();
  const Token right = next();
  if (!isOperand(right)) return columnError(right.column, "expected a state, number or label after '" + op.text + "'");
  auto l = resolve(left, right);
  if (!l) return std::unexpected(l.error());
  auto r = resolve(right, left);
  if (!r) return std::unexpected(r.error());
  n->kind = Node::Kind::Compare;
  n->op = opOf(op.text);
  n->left = *l;
  n->right = *r;
  for (const Node::Operand* o : {&n->left, &n->right})
    if (!o->state.empty()) noteVariable(o->state);
  return NodePtr(n);
}

Result<double> valueOf(const Node::Operand& o, const Condition::Lookup& lookup) {
  if (o.state.empty()) return o.number;
  const std::optional<double> v = lookup(o.state);
  if (!v) return fail(ErrorCode::NotFound, "unknown state '" + o.state + "'");
  return *v;
}

bool compare(Node::Op op, double a, double b) {
  switch (op) {
    case Node::Op::Eq: return a == b;
    case Node::Op::Ne: return a != b;
    case Node::Op::Lt: return a < b;
    case Node::Op::Le: return a <= b;
    case Node::Op::Gt: return a > b;
    case Node::Op::Ge: return a >= b;
  }
  return false;
}

// Both sides of and/or are evaluated: a missing state shows up whatever the other side says.
Result<bool> evaluateNode(const Node& n, const Condition::Lookup& lookup) {
  switch (n.kind) {
    case Node::Kind::Or:
    case Node::Kind::And: {
      auto a = evaluateNode(*n.a, lookup);
      if (!a) return a;
      auto b = evaluateNode(*n.b, lookup);
      if (!b) return b;
      return n.kind == Node::Kind::Or ? (*a || *b) : (*a && *b);
    }
    case Node::Kind::Not: {
      auto a = evaluateNode(*n.a, lookup);
      if (!a) return a;
      return !*a;
    }
    case Node::Kind::Truthy: {
      auto v = valueOf(n.left, lookup);
      if (!v) return std::unexpected(v.error());
      return *v != 0;
    }
    case Node::Kind::Compare: {
      auto a = valueOf(n.left, lookup);
      if (!a) return std::unexpected(a.error());
      auto b = valueOf(n.right, lookup);
      if (!b) return std::unexpected(b.error());
      return compare(n.op, *a, *b);
    }
  }
  return false;
}

}  // namespace

Result<Condition> Condition::parse(std::string_view text, const StateLabels& labels) {
  auto tokens = tokenize(text);
  if (!tokens) return std::unexpected(tokens.error());
  Parser parser(std::move(*tokens), labels);
  auto root = parser.parseAll();
  if (!root) return std::unexpected(root.error());
  Condition c;
  c.root_ = *root;
  c.variables_ = std::move(parser.variables);
  c.text_ = std::string(text);
  return c;
}

Result<bool> Condition::evaluate(const Lookup& lookup) const {
  if (root_ == nullptr) return fail(ErrorCode::InvalidState, "empty condition");
  return evaluateNode(*root_, lookup);
}

}  // namespace imp::study
