#include "runtime/console/console_api.hpp"

#include "runtime/control/requests.hpp"
#include "runtime/study/study_file.hpp"

namespace imp::console {

std::string apiError(std::string_view message, std::string_view field) {
  return json::formatJson({{"ok", false}, {"error", std::string(message)}, {"field", std::string(field)}});
}

namespace {

// The field an error of checkRequest names: its first "..." quoted word.
std::string fieldOf(const std::string& message) {
  const auto a = message.find('"');
  const auto b = a == std::string::npos ? a : message.find('"', a + 1);
  return b == std::string::npos ? "body" : message.substr(a + 1, b - a - 1);
}

}  // namespace

ApiReply postRequest(std::string_view body, bool isOperator, const Dispatcher& dispatch) {
  auto request = json::parseJson(body, "request body");
  if (!request) return {400, apiError(request.error().message, "body")};
  if (auto s = control::checkRequest(*request); !s) return {400, apiError(s.error().message, fieldOf(s.error().message))};
  const control::RequestKind* kind = control::findRequest((*request)["cmd"].get<std::string>());
  if (kind->drives && !isOperator)
    return {403, apiError("'" + std::string(kind->cmd) + "' drives the session: only the operator (with the token in " +
                              "the X-IMP-Token header) may send it; observers read and mark",
                          "X-IMP-Token")};
  const std::string replyLine = dispatch(*request);
  auto reply = json::parseJson(replyLine, "the daemon's reply");
  if (!reply || !reply->is_object()) return {500, apiError("the daemon's reply is not a JSON object", "body")};
  return {reply->value("ok", false) ? 200 : 409, replyLine};
}

Result<json::Json> studyForPage(const std::string& studyFile) {
  auto study = study::loadStudy(studyFile);
  if (!study) return std::unexpected(study.error());
  json::Json groups = json::Json::array(), tasks = json::Json::array(), markers = json::Json::array(),
             questionnaires = json::Json::array();
  for (const study::Group& g : study->groups) groups.push_back({{"id", g.id}, {"name", g.name}});
  for (const study::Task& t : study->tasks)
    tasks.push_back({{"id", t.id}, {"title", t.title}, {"instruction", t.instruction}, {"time_limit_s", t.timeLimitS}});
  for (const study::MarkerType& m : study->markers)
    markers.push_back({{"id", m.id}, {"label", m.label}, {"colour", m.colour}, {"severity", m.severity}});
  for (const study::Questionnaire& q : study->questionnaires) {
    json::Json items = json::Json::array(), labels = json::Json::array();
    for (const study::QuestionItem& i : q.items) items.push_back({{"id", i.id}, {"text", i.text}});
    for (const auto& [value, label] : q.scaleLabels) labels.push_back({{"value", json::number(value)}, {"label", label}});
    questionnaires.push_back({{"id", q.id},
                              {"when", q.when == study::Questionnaire::When::Before ? "before" : "after"},
                              {"scale", {{"min", json::number(q.scaleMin)}, {"max", json::number(q.scaleMax)}, {"labels", labels}}},
                              {"items", items}});
  }
  return json::Json{{"study", study->name}, {"file", studyFile},     {"groups", groups},
                    {"tasks", tasks},       {"markers", markers},    {"questionnaires", questionnaires}};
}

}  // namespace imp::console
