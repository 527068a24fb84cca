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

// Issue 30: a link planted at a name the station writes had its target overwritten. A file
// written whole and a file written as it goes both replace the link, never its target.
TEST(FileWrite, ALinkAtTheNameIsReplacedNeverWrittenThrough) {
  const fs::path dir = fs::temp_directory_path() / ("imp_file_link_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "victim") << "keep me";
  auto read = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  fs::create_symlink(dir / "victim", dir / "whole.yaml");
  ASSERT_TRUE(writeAtomically((dir / "whole.yaml").string(), "new"));
  fs::create_symlink(dir / "victim", dir / "stream.avi");
  auto stream = NewFile::create((dir / "stream.avi").string());
  ASSERT_TRUE(stream) << stream.error().message;
  std::ofstream(stream->openPath()) << "frames";
  EXPECT_EQ(read(dir / "victim"), "keep me");
  for (const char* name : {"whole.yaml", "stream.avi"}) EXPECT_FALSE(fs::is_symlink(dir / name)) << name;
  EXPECT_EQ(read(dir / "whole.yaml"), "new");
  EXPECT_EQ(read(dir / "stream.avi"), "frames");
  fs::remove_all(dir);
}

// Said before the work whose result goes there (issue 30: imp calibrate haptic --out).
TEST(FileWrite, CheckWritableNamesWhatIsWrong) {
  auto missing = checkWritable("/nonexistent_imp_dir/a.yaml");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().message, "/nonexistent_imp_dir/a.yaml: cannot write there: no folder /nonexistent_imp_dir");
  auto folder = checkWritable(fs::temp_directory_path().string());
  ASSERT_FALSE(folder);
  EXPECT_NE(folder.error().message.find("is a folder, a file name expected"), std::string::npos);
  EXPECT_TRUE(checkWritable((fs::temp_directory_path() / "imp_new_file.yaml").string()));
}

}  // namespace
}  // namespace imp::files
