// The success conditions of a study's tasks: precedence, labels, errors with their column,
// and a state the model does not have.
#include <gtest/gtest.h>

#include <map>

#include "runtime/study/condition.hpp"

namespace imp::study {
namespace {

const StateLabels kLabels{{"mode", {{0, "idle"}, {1, "setting"}, {2, "cooking"}}}};

// A model state of these values; anything else is unknown.
Condition::Lookup states(std::map<std::string, double, std::less<>> values) {
  return [values = std::move(values)](std::string_view name) -> std::optional<double> {
    const auto it = values.find(name);
    if (it == values.end()) return std::nullopt;
    return it->second;
  };
}

bool holds(const std::string& text, const Condition::Lookup& lookup) {
  auto c = Condition::parse(text, kLabels);
  EXPECT_TRUE(c) << text << ": " << c.error().message;
  if (!c) return false;
  auto r = c->evaluate(lookup);
  EXPECT_TRUE(r) << text << ": " << r.error().message;
  return r && *r;
}

std::string parseError(const std::string& text) {
  auto c = Condition::parse(text, kLabels);
  EXPECT_FALSE(c) << text << " parsed";
  return c ? "" : c.error().message;
}

TEST(StudyCondition, AndBindsTighterThanOrAndNotTighterThanBoth) {
  const auto s = states({{"a", 1}, {"b", 0}, {"c", 0}});
  EXPECT_TRUE(holds("a == 1 or b == 1 and c == 1", s)) << "a or (b and c)";
  EXPECT_FALSE(holds("(a == 1 or b == 1) and c == 1", s));
  EXPECT_TRUE(holds("not a == 0 and not b == 1", s)) << "(not a==0) and (not b==1)";
  EXPECT_FALSE(holds("not (a == 1 or b == 1)", s));
  EXPECT_TRUE(holds("not not a", s)) << "a bare state is true when not 0";
  EXPECT_FALSE(holds("b", s));
}

TEST(StudyCondition, EveryComparisonOnNumbers) {
  const auto s = states({{"timer", 330}, {"t", -2.5}});
  EXPECT_TRUE(holds("timer >= 330 and timer <= 330 and timer > 329.5 and timer < 331", s));
  EXPECT_TRUE(holds("timer != 320 and timer == 330", s));
  EXPECT_FALSE(holds("timer > 330", s));
  EXPECT_TRUE(holds("t == -2.5 and t < -2", s));
  EXPECT_TRUE(holds("1e3 > timer", s));
}

TEST(StudyCondition, LabelsResolveThroughTheComparedStatesLabels) {
  EXPECT_TRUE(holds("mode == \"cooking\"", states({{"mode", 2}})));
  EXPECT_TRUE(holds("\"setting\" == mode", states({{"mode", 1}})));
  EXPECT_FALSE(holds("mode == \"idle\"", states({{"mode", 2}})));
  EXPECT_TRUE(holds("mode > \"idle\"", states({{"mode", 2}})));
  const std::string unknown = parseError("mode == \"cookin\"");
  EXPECT_NE(unknown.find("column 9"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("cookin"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("cooking"), std::string::npos) << "lists the labels: " << unknown;
  const std::string unlabelled = parseError("function == \"grill\"");
  EXPECT_NE(unlabelled.find("'function' has no state_labels"), std::string::npos) << unlabelled;
  EXPECT_NE(parseError("\"idle\" == 3").find("column 1"), std::string::npos);
}

TEST(StudyCondition, SyntaxErrorsGiveTheColumn) {
  EXPECT_NE(parseError("mode = 2").find("column 6: '=' is not a comparison"), std::string::npos);
  EXPECT_NE(parseError("mode == ").find("column 9"), std::string::npos);
  EXPECT_NE(parseError("(mode == 1").find("column 11: expected ')' to close the '(' at column 1"), std::string::npos);
  EXPECT_NE(parseError("mode == 1 mode").find("column 11: unexpected 'mode'"), std::string::npos);
  EXPECT_NE(parseError("mode == \"idle").find("column 9: unterminated label"), std::string::npos);
  EXPECT_NE(parseError("timer >= 3.2.1").find("column 10"), std::string::npos);
  EXPECT_NE(parseError("3 and mode").find("column 1"), std::string::npos) << "a number alone is no condition";
  EXPECT_NE(parseError("mode == 1 and").find("at the end"), std::string::npos);
  EXPECT_NE(parseError("timer & 1").find("column 7"), std::string::npos);
}

// Issue 30: 20 000 '(' or 300 000 `not` overflowed the stack of the recursive parser (and a
// long and-chain that of evaluation and destruction); each is an error naming the limit.
TEST(StudyCondition, NestingIsBoundedWithAnErrorNamingTheLimit) {
  const std::string limit = std::to_string(kMaxConditionDepth);
  std::string parens = std::string(20000, '(') + "a" + std::string(20000, ')');
  EXPECT_NE(parseError(parens).find("nested deeper than " + limit), std::string::npos) << parseError(parens);
  std::string nots;
  for (int i = 0; i < 300000; ++i) nots += "not ";
  EXPECT_NE(parseError(nots + "a").find("nested deeper than " + limit), std::string::npos);
  std::string chain = "a";
  for (int i = 0; i < 100000; ++i) chain += " and a";
  EXPECT_NE(parseError(chain).find("nested deeper than " + limit), std::string::npos);
  // Within the limit all three parse and evaluate.
  const auto s = states({{"a", 1}});
  const int depth = kMaxConditionDepth - 1;
  EXPECT_TRUE(holds(std::string(static_cast<std::size_t>(depth), '(') + "a" + std::string(static_cast<std::size_t>(depth), ')'), s));
  nots.clear();
  for (int i = 0; i < depth - 1; ++i) nots += "not ";  // an even count: a itself
  EXPECT_TRUE(holds(nots + "a", s));
  chain = "a";
  for (int i = 0; i < depth - 1; ++i) chain += " and a";
  EXPECT_TRUE(holds(chain, s));
}

TEST(StudyCondition, AMissingStateIsAnErrorValueAndVariablesListsWhatItReads) {
  auto c = Condition::parse("mode == \"cooking\" and (timer >= 320 or lamp) and mode != 0", kLabels);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->variables(), (std::vector<std::string>{"mode", "timer", "lamp"}));
  auto r = c->evaluate(states({{"mode", 2}, {"timer", 400}}));
  ASSERT_FALSE(r) << "lamp is missing, even though the or already holds";
  EXPECT_NE(r.error().message.find("unknown state 'lamp'"), std::string::npos) << r.error().message;
  auto ok = c->evaluate(states({{"mode", 2}, {"timer", 400}, {"lamp", 0}}));
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_TRUE(*ok);
  EXPECT_FALSE(Condition().evaluate(states({}))) << "an empty condition never holds silently";
}

}  // namespace
}  // namespace imp::study
