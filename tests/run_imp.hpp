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

}  // namespace imp::test
