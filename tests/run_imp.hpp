#pragma once
// Runs the built `imp` binary as a user would and captures its exit code and output.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace imp::test {

struct Outcome {
  int exitCode;
  std::string output;
};

inline Outcome runImp(const std::string& args) {
  const std::string log =
      (std::filesystem::temp_directory_path() / ("imp_cli_" + std::to_string(::getpid()) + ".log")).string();
  const std::string cmd = std::string(IMP_BINARY_DIR) + "/runtime/app/imp " + args + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(log);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

// The same with stdout and stderr apart: for `--json`, whose stdout must be JSON alone.
struct SplitOutcome {
  int exitCode;
  std::string stdoutText, stderrText;
};

inline SplitOutcome runImpSplit(const std::string& args) {
  const auto base = std::filesystem::temp_directory_path() / ("imp_cli_" + std::to_string(::getpid()));
  const std::string out = base.string() + ".out", err = base.string() + ".err";
  const std::string cmd = std::string(IMP_BINARY_DIR) + "/runtime/app/imp " + args + " > " + out + " 2> " + err;
  const int status = std::system(cmd.c_str());
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    std::filesystem::remove(path);
    return text.str();
  };
  std::string o = slurp(out), e = slurp(err);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, std::move(o), std::move(e)};
}

}  // namespace imp::test
