// runtime/core/file_write: a file replaced atomically, also by several writers at once.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "runtime/core/file_write.hpp"

namespace imp::files {
namespace {

namespace fs = std::filesystem;

// The parallel sessions of `imp study simulate` each keep the same study.yaml: with one
// temporary name per path, one writer's rename took the other's file away.
TEST(FileWrite, WritersOfOnePathAtOnceAllSucceedAndLeaveNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / ("imp_file_write_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "study.yaml").string(), text(64 * 1024, 'x');
  std::vector<std::thread> writers;
  std::vector<int> failed(8, 0);
  for (int w = 0; w < 8; ++w)
    writers.emplace_back([&, w] {
      for (int i = 0; i < 20; ++i)
        if (!writeAtomically(path, text)) ++failed[w];
    });
  for (std::thread& t : writers) t.join();
  for (int w = 0; w < 8; ++w) EXPECT_EQ(failed[w], 0) << "writer " << w;
  std::ifstream in(path);
  std::stringstream read;
  read << in.rdbuf();
  EXPECT_EQ(read.str(), text);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << "only the file itself";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace imp::files
