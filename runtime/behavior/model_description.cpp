#include "runtime/behavior/model_description.hpp"

#include <tinyxml2.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>
#include <unordered_set>

namespace imp::behavior {

const char* toString(Causality c) {
  switch (c) {
    case Causality::Parameter: return "parameter";
    case Causality::CalculatedParameter: return "calculatedParameter";
    case Causality::Input: return "input";
    case Causality::Output: return "output";
    case Causality::Local: return "local";
    case Causality::Independent: return "independent";
  }
  return "?";
}

const char* toString(Variability v) {
  switch (v) {
    case Variability::Constant: return "constant";
    case Variability::Fixed: return "fixed";
    case Variability::Tunable: return "tunable";
    case Variability::Discrete: return "discrete";
    case Variability::Continuous: return "continuous";
  }
  return "?";
}

const char* toString(VarType t) {
  switch (t) {
    case VarType::Real: return "Real";
    case VarType::Integer: return "Integer";
    case VarType::Boolean: return "Boolean";
    case VarType::String: return "String";
    case VarType::Enumeration: return "Enumeration";
  }
  return "?";
}

const ScalarVariable* ModelDescription::find(std::string_view name) const {
  for (const auto& v : variables)
    if (v.name == name) return &v;
  return nullptr;
}

std::vector<const ScalarVariable*> ModelDescription::outputs() const {
  std::vector<const ScalarVariable*> out;
  for (const auto& v : variables)
    if (v.causality == Causality::Output) out.push_back(&v);
  return out;
}

namespace {

std::optional<Causality> parseCausality(std::string_view s) {
  if (s == "parameter") return Causality::Parameter;
  if (s == "calculatedParameter") return Causality::CalculatedParameter;
  if (s == "input") return Causality::Input;
  if (s == "output") return Causality::Output;
  if (s == "local") return Causality::Local;
  if (s == "independent") return Causality::Independent;
  return std::nullopt;
}

std::optional<Variability> parseVariability(std::string_view s) {
  if (s == "constant") return Variability::Constant;
  if (s == "fixed") return Variability::Fixed;
  if (s == "tunable") return Variability::Tunable;
  if (s == "discrete") return Variability::Discrete;
  if (s == "continuous") return Variability::Continuous;
  return std::nullopt;
}

std::optional<VarType> parseType(std::string_view s) {
  if (s == "Real") return VarType::Real;
  if (s == "Integer") return VarType::Integer;
  if (s == "Boolean") return VarType::Boolean;
  if (s == "String") return VarType::String;
  if (s == "Enumeration") return VarType::Enumeration;
  return std::nullopt;
}

std::optional<double> parseDouble(const char* text) {
  if (text == nullptr || *text == '\0') return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0') return std::nullopt;
  return v;
}

struct Range {
  std::optional<double> min, max;
};

class Parser {
 public:
  explicit Parser(const std::string& label) : label_(label) {}

  std::unexpected<Error> error(const tinyxml2::XMLElement* at, const std::string& message) const {
    // Built with append(): GCC 12 warns (-Wrestrict, a false positive) on operator+ here.
    std::string where;
    where.append(label_).append(": modelDescription.xml");
    if (at != nullptr) where.append(":").append(std::to_string(at->GetLineNum()));
    where.append(": ").append(message);
    return fail(ErrorCode::InvalidArgument, where);
  }

  Status parseExperiment(const tinyxml2::XMLElement* e, DefaultExperiment& out) const {
    struct Field {
      const char* name;
      std::optional<double>* slot;
    } fields[] = {{"startTime", &out.startTime}, {"stopTime", &out.stopTime},
                  {"tolerance", &out.tolerance}, {"stepSize", &out.stepSize}};
    for (const auto& f : fields) {
      const char* text = e->Attribute(f.name);
      if (text == nullptr) continue;
      *f.slot = parseDouble(text);
      if (!*f.slot || !std::isfinite(**f.slot))
        return error(e, std::string("DefaultExperiment ") + f.name + "='" + text + "' is not a finite number");
    }
    return {};
  }

  // min/max of a type element (a variable's or a SimpleType's), as numbers, min <= max.
  Status parseRange(const tinyxml2::XMLElement* type, const std::string& who, Range& out) const {
    for (auto [attr, slot] : {std::pair{"min", &out.min}, std::pair{"max", &out.max}}) {
      const char* text = type->Attribute(attr);
      if (text == nullptr) continue;
      *slot = parseDouble(text);
      if (!*slot) return error(type, who + attr + " '" + text + "' is not a number");
    }
    if (out.min && out.max && *out.min > *out.max) return error(type, who + "min is above max");
    return {};
  }

  // TypeDefinitions: the declared ranges of SimpleTypes; an Enumeration without min/max ranges
  // over its items' values.
  Status parseTypeDefinitions(const tinyxml2::XMLElement* defs) {
    for (auto* t = defs->FirstChildElement("SimpleType"); t != nullptr; t = t->NextSiblingElement("SimpleType")) {
      const char* name = t->Attribute("name");
      if (name == nullptr || *name == '\0') return error(t, "SimpleType without a name");
      const std::string who = std::string("SimpleType '") + name + "': ";
      const tinyxml2::XMLElement* type = t->FirstChildElement();
      if (type == nullptr) return error(t, who + "no type element");
      Range range;
      if (auto s = parseRange(type, who, range); !s) return s;
      if (std::string_view(type->Name()) == "Enumeration" && !range.min && !range.max)
        for (auto* item = type->FirstChildElement("Item"); item != nullptr; item = item->NextSiblingElement("Item")) {
          const auto value = parseDouble(item->Attribute("value"));
          if (!value) return error(item, who + "an Item without a numeric value");
          range.min = std::min(range.min.value_or(*value), *value);
          range.max = std::max(range.max.value_or(*value), *value);
        }
      types_[name] = range;
    }
    return {};
  }

  // A number variable's range: its declaredType's, overridden by its own min/max.
  Status parseDeclaredRange(const tinyxml2::XMLElement* type, const std::string& who, ScalarVariable& v) const {
    if (v.type == VarType::String || v.type == VarType::Boolean) return {};
    Range range;
    if (const char* declared = type->Attribute("declaredType")) {
      v.declaredType = declared;
      const auto it = types_.find(declared);
      if (it == types_.end()) return error(type, who + "declaredType '" + declared + "' is not in TypeDefinitions");
      range = it->second;
    }
    if (auto s = parseRange(type, who, range); !s) return s;
    v.min = range.min;
    v.max = range.max;
    return {};
  }

  Result<ScalarVariable> parseVariable(const tinyxml2::XMLElement* e) const {
    ScalarVariable v;
    v.line = e->GetLineNum();
    const char* name = e->Attribute("name");
    if (name == nullptr || *name == '\0') return error(e, "ScalarVariable without a name");
    v.name = name;
    const std::string who = "variable '" + v.name + "': ";
    const char* vr = e->Attribute("valueReference");
    if (vr == nullptr) return error(e, who + "no valueReference");
    const std::string_view vrText(vr);
    auto [ptr, ec] = std::from_chars(vrText.data(), vrText.data() + vrText.size(), v.valueReference);
    if (ec != std::errc{} || ptr != vrText.data() + vrText.size())
      return error(e, who + "valueReference '" + vrText.data() + "' is not an unsigned integer");
    if (const char* c = e->Attribute("causality")) {
      auto parsed = parseCausality(c);
      if (!parsed) return error(e, who + "unknown causality '" + c + "'");
      v.causality = *parsed;
    }
    if (const char* s = e->Attribute("variability")) {
      auto parsed = parseVariability(s);
      if (!parsed) return error(e, who + "unknown variability '" + s + "'");
      v.variability = *parsed;
    }
    if (const char* d = e->Attribute("description")) v.description = d;
    if (const char* i = e->Attribute("initial")) {
      const std::string_view initial(i);
      if (initial != "exact" && initial != "approx" && initial != "calculated")
        return error(e, who + "unknown initial '" + i + "'");
      v.initial = i;
    }
    const tinyxml2::XMLElement* type = nullptr;
    for (auto* child = e->FirstChildElement(); child != nullptr; child = child->NextSiblingElement()) {
      if (!parseType(child->Name())) continue;
      if (type != nullptr) return error(child, who + "more than one type element");
      type = child;
    }
    if (type == nullptr) return error(e, who + "no type element (Real, Integer, Boolean, String, Enumeration)");
    v.type = *parseType(type->Name());
    if (auto s = parseDeclaredRange(type, who, v); !s) return std::unexpected(s.error());
    if (const char* start = type->Attribute("start")) {
      v.start = start;
      if (v.type != VarType::String && v.type != VarType::Boolean && !parseDouble(start))
        return error(type, who + "start '" + start + "' is not a number");
      if (v.type == VarType::Boolean && std::string_view(start) != "true" && std::string_view(start) != "false" &&
          std::string_view(start) != "0" && std::string_view(start) != "1")
        return error(type, who + "Boolean start '" + start + "' is not true/false");
    }
    return v;
  }

 private:
  std::string label_;
  std::map<std::string, Range, std::less<>> types_;
};

}  // namespace

Result<ModelDescription> parseModelDescription(std::string_view xml, const std::string& label) {
  Parser p(label);
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    return fail(ErrorCode::InvalidArgument, label + ": modelDescription.xml:" + std::to_string(doc.ErrorLineNum()) +
                                                ": not well-formed XML (" + doc.ErrorStr() + ")");
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || std::string_view(root->Name()) != "fmiModelDescription")
    return p.error(root, "the root element is not fmiModelDescription");
  ModelDescription md;
  const char* version = root->Attribute("fmiVersion");
  if (version == nullptr) return p.error(root, "no fmiVersion attribute");
  md.fmiVersion = version;
  if (md.fmiVersion.rfind("2.", 0) != 0 && md.fmiVersion != "2")
    return p.error(root, "fmiVersion '" + md.fmiVersion + "' is not 2.0 (this host implements FMI 2.0)");
  if (const char* n = root->Attribute("modelName")) md.modelName = n;
  const char* guid = root->Attribute("guid");
  if (guid == nullptr || *guid == '\0') return p.error(root, "no guid attribute");
  md.guid = guid;
  if (const char* d = root->Attribute("description")) md.description = d;
  if (const char* g = root->Attribute("generationTool")) md.generationTool = g;

  const tinyxml2::XMLElement* cs = root->FirstChildElement("CoSimulation");
  if (cs == nullptr) return p.error(root, "no CoSimulation element: this FMU is not for co-simulation");
  const char* id = cs->Attribute("modelIdentifier");
  if (id == nullptr || *id == '\0') return p.error(cs, "CoSimulation has no modelIdentifier");
  md.modelIdentifier = id;
  if (md.modelIdentifier.find_first_of("/\\") != std::string::npos || md.modelIdentifier.find("..") != std::string::npos)
    return p.error(cs, "modelIdentifier '" + md.modelIdentifier + "' is not a plain file name");
  md.canHandleVariableStep = cs->BoolAttribute("canHandleVariableCommunicationStepSize", false);

  if (const auto* de = root->FirstChildElement("DefaultExperiment"))
    if (auto s = p.parseExperiment(de, md.defaultExperiment); !s) return std::unexpected(s.error());

  if (const auto* defs = root->FirstChildElement("TypeDefinitions"))
    if (auto s = p.parseTypeDefinitions(defs); !s) return std::unexpected(s.error());

  const tinyxml2::XMLElement* vars = root->FirstChildElement("ModelVariables");
  if (vars == nullptr) return p.error(root, "no ModelVariables element");
  std::unordered_set<std::string> names;
  for (auto* e = vars->FirstChildElement("ScalarVariable"); e != nullptr; e = e->NextSiblingElement("ScalarVariable")) {
    auto v = p.parseVariable(e);
    if (!v) return std::unexpected(v.error());
    if (!names.insert(v->name).second) return p.error(e, "variable '" + v->name + "' is declared twice");
    md.variables.push_back(std::move(*v));
  }
  return md;
}

}  // namespace imp::behavior
