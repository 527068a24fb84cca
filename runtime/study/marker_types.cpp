#include "runtime/study/marker_types.hpp"

#include <cctype>
#include <set>

namespace imp::study {
namespace {

bool isColour(const std::string& s) {
  if (s.size() != 7 || s[0] != '#') return false;
  for (std::size_t i = 1; i < s.size(); ++i)
    if (!std::isxdigit(static_cast<unsigned char>(s[i]))) return false;
  return true;
}

// Ids are sent back by pages and written into the timeline and the report's HTML: a plain
// word keeps them out of every quoting question.
bool isPlainId(const std::string& s) {
  if (s.empty() || s.size() > 32) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
  return true;
}

Result<MarkerType> parseMarkerType(const ParamNode& n) {
  if (!n.isMap()) return n.error("expected {id, label, colour, severity}");
  if (auto s = n.checkKeys({"id", "label", "colour", "severity"}); !s) return std::unexpected(s.error());
  MarkerType m;
  auto id = n.get<std::string>("id");
  if (!id) return std::unexpected(id.error());
  if (!isPlainId(*id)) return (*n.at("id"))->error("expected 1 to 32 letters, digits, '_' or '-'");
  m.id = *id;
  auto label = n.getOr<std::string>("label", m.id);
  if (!label) return std::unexpected(label.error());
  if (label->empty() || label->size() > 64) return (*n.at("label"))->error("expected 1 to 64 bytes");
  m.label = *label;
  auto colour = n.get<std::string>("colour");
  if (!colour) return std::unexpected(colour.error());
  if (!isColour(*colour)) return (*n.at("colour"))->error("expected \"#rrggbb\" (six hex digits)");
  m.colour = *colour;
  auto severity = n.get<int>("severity");
  if (!severity) return std::unexpected(severity.error());
  if (*severity < 1 || *severity > 4) return (*n.at("severity"))->error("expected 1 (minor) to 4 (critical)");
  m.severity = *severity;
  return m;
}

}  // namespace

Result<std::vector<MarkerType>> parseMarkerTypes(const ParamNode& root) {
  std::vector<MarkerType> out;
  const ParamNode* list = root.find("markers");
  if (list == nullptr || list->isNull()) return out;
  if (!list->isList()) return list->error("expected a list of {id, label, colour, severity}");
  std::set<std::string> seen;
  for (const ParamNode& item : list->items()) {
    auto m = parseMarkerType(item);
    if (!m) return std::unexpected(m.error());
    if (!seen.insert(m->id).second) return item.error("duplicate marker type id '" + m->id + "'");
    out.push_back(std::move(*m));
  }
  return out;
}

const MarkerType* findMarkerType(const std::vector<MarkerType>& types, std::string_view id) {
  for (const MarkerType& m : types)
    if (m.id == id) return &m;
  return nullptr;
}

}  // namespace imp::study
