// `imp study <what>`: usability studies (dissertation ch. 5). `imp study report STUDY_DIR`
// turns the sessions' timelines into the tables of 5.3.4, CSVs, box plots and index.html;
// `imp study simulate STUDY_FILE` runs a whole study on the simulated rig, then reports it.
#include <filesystem>
#include <map>
#include <iostream>

#include "runtime/app/command.hpp"
#include "runtime/app/study_labels.hpp"
#include "runtime/app/study_simulate.hpp"

namespace imp::app {
namespace {

struct ReportArgs {
  std::string studyDir;
  double alpha = 0.1;
  std::string out;  // empty: STUDY_DIR/report
  bool json = false;
  study::ErrorCount errors = study::ErrorCount::All;
};

int studyReport(const ReportArgs& args) {
  return reportStudy(args.studyDir, args.out, args.alpha, args.json, args.errors);
}

CLI::App* reportOptions(CLI::App& study, ReportArgs& a) {
  CLI::App* r =
      study.add_subcommand("report", "Tables 5.1-5.4 of the sessions' timelines: ANOVA, Tukey HSD, plots, HTML");
  r->add_option("STUDY_DIR", a.studyDir, "The study folder (with sessions/*/timeline.jsonl)")->required();
  r->add_option("--alpha", a.alpha, "Significance level of the ANOVA and Tukey HSD")
      ->check(finiteWithin(1e-6, 0.5))
      ->capture_default_str();
  r->add_option("--out", a.out, "Directory for index.html, the CSVs and plots/ (default STUDY_DIR/report)");
  r->add_flag("--json", a.json, "Print the figures as JSON");
  const std::map<std::string, study::ErrorCount> counts{{"all", study::ErrorCount::All}, {"erring", study::ErrorCount::Erring}};
  r->add_option("--errors", a.errors,
                "Errors counted over every ended task (all), or over the participants who made errors "
                "(erring: Table 5.1's count); the JSON has both")
      ->transform(CLI::CheckedTransformer(counts, CLI::ignore_case))
      ->default_str("all");
  return r;
}

Command addReportCommand(CLI::App& study) { return addCommand<ReportArgs>(study, reportOptions, studyReport); }

// The subcommands of `imp study`: a new one adds its line here.
using AddSubcommand = Command (*)(CLI::App&);
constexpr AddSubcommand kStudySubcommands[] = {addReportCommand, addStudySimulateCommand};

}  // namespace

Command addStudyCommand(CLI::App& app) {
  CLI::App* group = app.add_subcommand("study", "Usability studies (dissertation ch. 5)");
  std::vector<Command> children;
  for (AddSubcommand add : kStudySubcommands) children.push_back(add(*group));
  return commandGroup(group, std::move(children));
}

}  // namespace imp::app
