// runtime/core/json: parse errors name the byte offset, numbers print as rounded, and
// the three layouts the writers share.
#include <gtest/gtest.h>

#include <cmath>

#include "runtime/core/json.hpp"

namespace imp::json {
namespace {

TEST(Json, ParseErrorsNameWhatAndTheByteOffset) {
  auto bad = parseJson("{\"a\": oops}", "station.json");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(bad.error().message.rfind("station.json: byte 6: syntax error while parsing value", 0), 0u)
      << bad.error().message;
  auto truncated = parseJson("{\"a\": [1, 2", "line");
  ASSERT_FALSE(truncated);
  EXPECT_NE(truncated.error().message.find("line: byte 11: "), std::string::npos)  // the end of the text
      << truncated.error().message;
  auto trailing = parseJson("{} x", "line");
  ASSERT_FALSE(trailing);
  EXPECT_NE(trailing.error().message.find("expected end of input"), std::string::npos) << trailing.error().message;
  auto empty = parseJson("", "line");
  ASSERT_FALSE(empty);
  EXPECT_NE(empty.error().message.find("line: byte 0: "), std::string::npos) << empty.error().message;
  auto huge = parseJson("[1e999]", "line");
  ASSERT_FALSE(huge);
  EXPECT_EQ(huge.error().message, "line: number overflow parsing '1e999'");
}

// Issue 30: {"cmd":"status","cmd":"shutdown"} shut the daemon down (the last key won).
// A key twice in one object is an error naming it, at any depth; the same key in two
// objects is not.
TEST(Json, DuplicateKeysAreRefusedNamingTheKey) {
  auto twice = parseJson(R"({"cmd":"status","cmd":"shutdown"})", "request");
  ASSERT_FALSE(twice);
  EXPECT_EQ(twice.error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(twice.error().message, "request: duplicate key \"cmd\" (each key once)");
  auto nested = parseJson(R"({"a": [{"x": 1}, {"x": 2, "y": {"k": 1, "k": 2}}]})", "line");
  ASSERT_FALSE(nested);
  EXPECT_NE(nested.error().message.find("duplicate key \"k\""), std::string::npos) << nested.error().message;
  auto apart = parseJson(R"({"x": {"x": 1}, "y": [{"x": 2}, {"x": 3}]})", "line");
  EXPECT_TRUE(apart) << apart.error().message;
}

// Issue 30, second pass: the lexer ended the input at a NUL, so a request smuggled after one
// was dropped without a word. A NUL anywhere is refused with its offset.
TEST(Json, ANulByteIsRefusedNotTakenForTheEnd) {
  using namespace std::string_literals;
  auto smuggled = parseJson("{\"cmd\":\"mark\",\"note\":\"first\"}\0{\"cmd\":\"stop-session\"}"s, "request");
  ASSERT_FALSE(smuggled);
  EXPECT_EQ(smuggled.error().message, "request: byte 29: a NUL byte");
  auto inString = parseJson("{\"note\":\"a\0b\"}"s, "request");
  ASSERT_FALSE(inString);
  EXPECT_NE(inString.error().message.find("byte 10"), std::string::npos) << inString.error().message;
  EXPECT_TRUE(parseJson(R"({"note":"a\u0000b"})", "request")) << "an escaped NUL is a string's business";
}

// Build §2 of issue 30: a text nested past 100 levels is refused, not built.
TEST(Json, NestingPastTheBoundIsRefused) {
  auto deep = parseJson(std::string(200000, '[') + std::string(200000, ']'), "request");
  ASSERT_FALSE(deep);
  EXPECT_EQ(deep.error().message, "request: nested deeper than 100 levels");
  auto fine = parseJson(std::string(50, '[') + std::string(50, ']'), "request");
  EXPECT_TRUE(fine) << fine.error().message;
}

TEST(Json, ParseKeepsMemberOrderAndGetStringChecksTheType) {
  auto doc = parseJson(R"({"z": "last", "a": 1, "m": null})", "doc");
  ASSERT_TRUE(doc) << doc.error().message;
  EXPECT_EQ(formatJson(*doc), R"({"z": "last", "a": 1, "m": null})");
  EXPECT_EQ(getString(*doc, "z"), "last");
  EXPECT_FALSE(getString(*doc, "a")) << "a number is not a string";
  EXPECT_FALSE(getString(*doc, "missing"));
  EXPECT_FALSE(getString(Json::array({1, 2}), "z"));
  EXPECT_EQ(kindOf((*doc)["z"]), "a string");
  EXPECT_EQ(kindOf(Json::array()), "an array");
  EXPECT_EQ(kindOf((*doc)["m"]), "null");
}

TEST(Json, NumbersPrintAsRounded) {
  EXPECT_EQ(formatJson(significant(0.054670001, 4)), "0.05467");
  EXPECT_EQ(formatJson(significant(123456.0, 4)), "123500");
  EXPECT_EQ(formatJson(fixed(2.0 / 3.0, 3)), "0.667");
  EXPECT_EQ(formatJson(fixed(10.0000001, 3)), "10") << "a whole value prints without \".0\"";
  EXPECT_EQ(formatJson(number(0.1)), "0.1");
  EXPECT_EQ(formatJson(number(-3.0)), "-3");
  EXPECT_EQ(formatJson(number(1e300)), "1e+300");
  EXPECT_EQ(formatJson(fixed(1e300, 3)), "1e+300");
  for (double x : {NAN, INFINITY, -INFINITY}) {
    EXPECT_TRUE(number(x).is_null());
    EXPECT_TRUE(significant(x, 4).is_null());
    EXPECT_TRUE(fixed(x, 2).is_null());
  }
}

TEST(Json, LayoutsWireLineAndBlock) {
  const Json j = {{"frames", 6},
                  {"tracking", {{"stereo", 5}, {"lost", 1}}},
                  {"image", {640, 480}},
                  {"stage_ms", {{"detect", {{"p50", 1.5}}}, {"hand", {{"p50", 0.25}}}}},
                  {"empty", Json::object()}};
  EXPECT_EQ(formatJson(j, Layout::Wire),
            R"({"frames":6,"tracking":{"stereo":5,"lost":1},"image":[640,480],"stage_ms":{"detect":{"p50":1.5},)"
            R"("hand":{"p50":0.25}},"empty":{}})");
  EXPECT_EQ(formatJson(j, Layout::Line),
            R"({"frames": 6, "tracking": {"stereo": 5, "lost": 1}, "image": [640, 480], )"
            R"("stage_ms": {"detect": {"p50": 1.5}, "hand": {"p50": 0.25}}, "empty": {}})");
  EXPECT_EQ(formatJson(j, Layout::Block),
            "{\n"
            "  \"frames\": 6,\n"
            "  \"tracking\": {\"stereo\": 5, \"lost\": 1},\n"
            "  \"image\": [640, 480],\n"
            "  \"stage_ms\": {\n"
            "    \"detect\": {\"p50\": 1.5},\n"
            "    \"hand\": {\"p50\": 0.25}\n"
            "  },\n"
            "  \"empty\": {}\n"
            "}");
  auto back = parseJson(formatJson(j, Layout::Block), "block");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(*back, j);
}

TEST(Json, StringsAreEscapedAndBadUtf8DoesNotThrow) {
  const Json j = {{"name", "a\"b\\c\n\x01"}, {"raw", std::string("\xff\xfe ok")}};
  const std::string text = formatJson(j);
  EXPECT_EQ(text, "{\"name\": \"a\\\"b\\\\c\\n\\u0001\", \"raw\": \"\xef\xbf\xbd\xef\xbf\xbd ok\"}");
  auto back = parseJson(text, "text");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ((*back)["name"], "a\"b\\c\n\x01");
}

}  // namespace
}  // namespace imp::json
