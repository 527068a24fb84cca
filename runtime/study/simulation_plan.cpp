#include "runtime/study/simulation_plan.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "runtime/core/file_write.hpp"
#include "runtime/core/json.hpp"
#include "runtime/study/participant_script.hpp"

namespace imp::study {
namespace {

namespace fs = std::filesystem;

json::Json operatorJson(const std::vector<OperatorAction>& actions) {
  json::Json list = json::Json::array();
  for (const OperatorAction& a : actions) {
    json::Json c = {{"at", json::fixed(a.atS, 3)}, {"cmd", a.cmd}};
    if (!a.note.empty()) c["note"] = a.note;
    if (a.cmd == "answer") c.update({{"questionnaire", a.questionnaire}, {"item", a.item}, {"value", json::number(a.value)}});
    list.push_back(c);
  }
  return list;
}

// One participant's session: the operator's plan, the study, the folders.
std::string sessionText(const Study& st, const SimulatedParticipant& p, const ParticipantPlan& plan,
                        const SimulationChoices& choices, const std::string& studyDir) {
  const json::Json session = {{"study", fs::absolute(st.file).string()}, {"participant", p.id}, {"group", p.group},
                              {"dir", studyDir}, {"video", choices.video}, {"raw", choices.raw},
                              {"operator", operatorJson(plan.operatorActions)}};
  return "# imp study simulate: participant " + p.id + " of group " + p.group + "\n" +
         json::formatJson(session, json::Layout::Block) + "\n";
}

}  // namespace

Result<std::vector<SimulatedParticipant>> planSimulation(const Study& st, const SimulationChoices& choices,
                                                         const std::string& studyDir) {
  const Simulation& sim = *st.simulate;
  const int perGroup = choices.perGroup > 0 ? choices.perGroup : sim.participantsPerGroup;
  std::vector<SimulatedParticipant> all;
  std::uint64_t index = 0;
  for (const Group& g : st.groups) {
    const auto skill = sim.skills.find(g.id);
    if (skill == sim.skills.end())
      return fail(ErrorCode::InvalidArgument, st.file + ": simulate.skills has no skill for group '" + g.id + "'");
    for (int i = 1; i <= perGroup; ++i, ++index) {
      char id[80];
      std::snprintf(id, sizeof id, "%s%02d", g.id.c_str(), i);
      const std::string base = studyDir + "/sim/" + id;
      SimulatedParticipant p{id, g.id, sim.runConfig, base + ".scenario.yaml", base + ".session.yaml", base, 0, 0};
      auto plan = planParticipant(st, st.prototype, skill->second, sim.seed * 1000 + index);
      if (!plan) return withContext(plan.error(), "participant " + p.id + ": ");
      p.simulatedS = plan->durationS;
      p.frames = static_cast<std::uint64_t>(std::ceil((plan->durationS + 10.0) * 60.0));  // above any camera's rate
      if (auto s = files::writeAtomically(p.scenario, plan->scenarioYaml); !s) return std::unexpected(s.error());
      if (auto s = files::writeAtomically(p.session, sessionText(st, p, *plan, choices, studyDir)); !s)
        return std::unexpected(s.error());
      all.push_back(std::move(p));
    }
  }
  return all;
}

}  // namespace imp::study
