// The harnesses without libFuzzer (GCC builds, the release suite): each file named on the
// command line - or each file in each folder named - goes through LLVMFuzzerTestOneInput
// once. So the seed corpora and the regression inputs of crashes fixed run in every suite.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

int replayFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "replay: cannot read %s\n", path.c_str());
    return 1;
  }
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int failures = 0, inputs = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path arg(argv[i]);
    if (!std::filesystem::is_directory(arg)) {
      failures += replayFile(arg), ++inputs;
      continue;
    }
    for (const auto& entry : std::filesystem::directory_iterator(arg))
      if (entry.is_regular_file()) failures += replayFile(entry.path()), ++inputs;
  }
  std::printf("replay: %d inputs, %d unreadable\n", inputs, failures);
  // A corpus that is empty or missing would make this test pass on nothing.
  return failures == 0 && inputs > 0 ? 0 : 1;
}
