// Bad FMUs give clear errors naming the FMU (and the line, variable or platform), never a crash.
#include <gtest/gtest.h>
#include <zip.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "runtime/behavior/fmu_archive.hpp"
#include "runtime/behavior/fmu_simulation.hpp"
#include "tests/behavior_test_util.hpp"
#include "tests/run_imp.hpp"

namespace fs = std::filesystem;
using imp::behavior::FmuArchive;
using imp::behavior::FmuSimulation;

namespace {

class FmuErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("imp_fmu_err_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::string read(const std::string& p) const {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  // Members of the real hot-mixer FMU, to build variants of it.
  std::string mixerXml() {
    unpacked_ = FmuArchive::open(imp::test::hotMixerFmu()).value_or(nullptr);
    EXPECT_TRUE(unpacked_);
    return read(unpacked_->unpackDir() + "/modelDescription.xml");
  }
  std::string mixerSo() { return read(unpacked_->binaryPath()); }

  std::string makeZip(const std::string& name, const std::vector<std::pair<std::string, std::string>>& members,
                      zip_int32_t method = ZIP_CM_DEFAULT) {
    const std::string p = path(name);
    int err = 0;
    zip_t* z = zip_open(p.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
    EXPECT_NE(z, nullptr);
    keep_.clear();
    for (const auto& [member, data] : members) {
      keep_.push_back(data);
      zip_source_t* src = zip_source_buffer(z, keep_.back().data(), keep_.back().size(), 0);
      const zip_int64_t index = zip_file_add(z, member.c_str(), src, ZIP_FL_OVERWRITE);
      EXPECT_GE(index, 0);
      EXPECT_EQ(zip_set_file_compression(z, static_cast<zip_uint64_t>(index), method, 0), 0);
    }
    EXPECT_EQ(zip_close(z), 0);
    return p;
  }

  std::string openError(const std::string& p) {
    auto fmu = FmuSimulation::open(p);
    EXPECT_FALSE(fmu) << p << " opened";
    return fmu ? "" : fmu.error().message;
  }

  fs::path dir_;
  std::unique_ptr<FmuArchive> unpacked_;
  std::vector<std::string> keep_;  // libzip reads the buffers at zip_close
};

TEST_F(FmuErrors, MissingAndZeroByteFiles) {
  EXPECT_NE(openError(path("absent.fmu")).find("absent.fmu: no such FMU file"), std::string::npos);
  std::ofstream(path("empty.fmu")).close();
  EXPECT_NE(openError(path("empty.fmu")).find("empty.fmu: zero-byte file, not an FMU"), std::string::npos);
}

// Where a member's data starts in the archive: after its local header (PK\3\4, 30 bytes), its
// name and its extra field; and how many compressed bytes it has.
std::pair<std::size_t, std::size_t> memberData(const std::string& zipPath, const std::string& bytes,
                                               const std::string& member) {
  int err = 0;
  zip_t* z = zip_open(zipPath.c_str(), ZIP_RDONLY, &err);
  zip_stat_t st;
  const bool found = z != nullptr && zip_stat(z, member.c_str(), 0, &st) == 0;
  if (z != nullptr) zip_discard(z);
  if (!found) return {std::string::npos, 0};
  const std::string signature("PK\x03\x04", 4);
  for (std::size_t at = bytes.find(signature); at != std::string::npos && at + 30 < bytes.size();
       at = bytes.find(signature, at + 1)) {
    const auto u16 = [&](std::size_t off) {
      return static_cast<std::size_t>(static_cast<unsigned char>(bytes[at + off]) |
                                      static_cast<unsigned char>(bytes[at + off + 1]) << 8);
    };
    if (u16(26) == member.size() && bytes.compare(at + 30, member.size(), member) == 0)
      return {at + 30 + u16(26) + u16(28), static_cast<std::size_t>(st.comp_size)};
  }
  return {std::string::npos, 0};
}

TEST_F(FmuErrors, CorruptAndTruncatedArchives) {
  std::ofstream(path("garbage.fmu")) << "this is not a zip file at all, just text";
  EXPECT_NE(openError(path("garbage.fmu")).find("garbage.fmu: not a valid FMU zip archive"), std::string::npos);
  const std::string whole = read(imp::test::hotMixerFmu());
  std::ofstream(path("half.fmu"), std::ios::binary) << whole.substr(0, whole.size() / 2);
  const std::string e = openError(path("half.fmu"));
  EXPECT_NE(e.find("half.fmu"), std::string::npos) << e;

  // One flipped byte inside the binary's data, deflated (inflate or CRC catches it) and stored
  // (only the CRC can): refused before dlopen sees the file, its unpack folder removed, and
  // `imp fmu run/info` exit 2 (it was a crash in dlopen, exit 139).
  const std::string so = "binaries/linux64/hot_mixer.so";
  const std::string stored = makeZip("stored.fmu", {{"modelDescription.xml", mixerXml()}, {so, mixerSo()}}, ZIP_CM_STORE);
  unpacked_.reset();
  const fs::path tmp = dir_ / "tmp";
  fs::create_directories(tmp);
  const char* oldTmp = std::getenv("TMPDIR");
  const std::string savedTmp = oldTmp != nullptr ? oldTmp : "";
  for (const std::string& source : {imp::test::hotMixerFmu(), stored}) {
    std::string bytes = read(source);
    const auto [offset, compressed] = memberData(source, bytes, so);
    ASSERT_NE(offset, std::string::npos) << source;
    ASSERT_GT(compressed, 1000u);
    bytes[offset + compressed / 2] = static_cast<char>(bytes[offset + compressed / 2] ^ 0x10);
    std::ofstream(path("flipped.fmu"), std::ios::binary) << bytes;
    ::setenv("TMPDIR", tmp.c_str(), 1);  // the unpack folder lands here, where it can be looked for
    const std::string message = openError(path("flipped.fmu"));
    EXPECT_NE(message.find("flipped.fmu: '" + so + "'"), std::string::npos) << message;
    EXPECT_NE(message.find("corrupt"), std::string::npos) << message;
    EXPECT_TRUE(fs::is_empty(tmp)) << source << ": no unpack folder is left behind";
    for (const char* cmd : {"fmu run ", "fmu info "}) {
      auto r = imp::test::runImp(cmd + path("flipped.fmu"));
      EXPECT_EQ(r.exitCode, 2) << cmd << r.output;
      EXPECT_NE(r.output.find("corrupt"), std::string::npos) << r.output;
      EXPECT_TRUE(fs::is_empty(tmp)) << cmd;
    }
    if (oldTmp != nullptr) ::setenv("TMPDIR", savedTmp.c_str(), 1);
    else ::unsetenv("TMPDIR");
  }
}

TEST_F(FmuErrors, WrongPlatformNamesWhatTheFmuHas) {
  const std::string xml = mixerXml();
  const std::string p = makeZip("win.fmu", {{"modelDescription.xml", xml}, {"binaries/win64/hot_mixer.dll", "MZ..."}});
  const std::string e = openError(p);
  EXPECT_NE(e.find("win.fmu: no binaries/linux64/hot_mixer.so in the archive: wrong platform (binaries for: win64)"),
            std::string::npos)
      << e;
  const std::string notElf = makeZip("notelf.fmu", {{"modelDescription.xml", xml}, {"binaries/linux64/hot_mixer.so", "junk"}});
  EXPECT_NE(openError(notElf).find("notelf.fmu: cannot load binaries/linux64/hot_mixer.so"), std::string::npos);
}

// Two members of one name: the last one won in silence (issue 30, hostile pass 4, case 8).
// libzip writes no such archive, so a second member's name is patched to the first's (same
// length, in the local header and the central directory alike).
TEST_F(FmuErrors, AMemberNamedTwiceIsRefused) {
  const std::string xml = mixerXml();
  const std::string p = makeZip("dup.fmu", {{"modelDescription.xml", xml},
                                            {"zzzzzDescription.xml", xml},
                                            {"binaries/linux64/hot_mixer.so", mixerSo()}});
  std::string bytes = read(p);
  for (std::size_t at = 0; (at = bytes.find("zzzzzDescription.xml", at)) != std::string::npos;) bytes.replace(at, 5, "model");
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
  auto fmu = FmuArchive::open(p);
  ASSERT_FALSE(fmu);
  EXPECT_NE(fmu.error().message.find("dup.fmu: member 'modelDescription.xml' is in the archive twice"), std::string::npos)
      << fmu.error().message;
}

TEST_F(FmuErrors, BadModelDescriptionGivesFileAndLine) {
  const std::string so = (mixerXml(), mixerSo());
  struct Case {
    std::string xml, expect;
  } cases[] = {
      {"<fmiModelDescription fmiVersion=\"2.0\"", "modelDescription.xml:1: not well-formed XML"},
      {"<other/>", "the root element is not fmiModelDescription"},
      {"<fmiModelDescription fmiVersion=\"3.0\" guid=\"g\"/>", "fmiVersion '3.0' is not 2.0"},
      {"<fmiModelDescription fmiVersion=\"2.0\" guid=\"g\">\n<ModelVariables/>\n</fmiModelDescription>",
       "no CoSimulation element"},
      {"<fmiModelDescription fmiVersion=\"2.0\" guid=\"g\">\n<CoSimulation modelIdentifier=\"hot_mixer\"/>\n"
       "<ModelVariables>\n<ScalarVariable name=\"x\" valueReference=\"-3\"><Real/></ScalarVariable>\n"
       "</ModelVariables>\n</fmiModelDescription>",
       "modelDescription.xml:4: variable 'x': valueReference '-3' is not an unsigned integer"},
      {"<fmiModelDescription fmiVersion=\"2.0\" guid=\"g\">\n<CoSimulation modelIdentifier=\"hot_mixer\"/>\n"
       "<ModelVariables>\n<ScalarVariable name=\"x\" valueReference=\"1\"/>\n"
       "</ModelVariables>\n</fmiModelDescription>",
       "modelDescription.xml:4: variable 'x': no type element"},
      {"<fmiModelDescription fmiVersion=\"2.0\" guid=\"g\">\n<CoSimulation modelIdentifier=\"../evil\"/>\n"
       "<ModelVariables/>\n</fmiModelDescription>",
       "modelIdentifier '../evil' is not a plain file name"},
  };
  int n = 0;
  for (const auto& c : cases) {
    const std::string p = makeZip("bad" + std::to_string(n++) + ".fmu",
                                  {{"modelDescription.xml", c.xml}, {"binaries/linux64/hot_mixer.so", so}});
    const std::string e = openError(p);
    EXPECT_NE(e.find(c.expect), std::string::npos) << e;
    EXPECT_NE(e.find(".fmu"), std::string::npos) << "names the FMU: " << e;
  }
  const std::string none = makeZip("noxml.fmu", {{"binaries/linux64/hot_mixer.so", so}});
  EXPECT_NE(openError(none).find("noxml.fmu: no modelDescription.xml"), std::string::npos);
}

TEST_F(FmuErrors, GuidMismatchIsRefusedByTheModelAndReported) {
  std::string xml = mixerXml();
  const std::string so = mixerSo();
  const auto at = xml.find("4f1b7c2e");
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, 8, "00000000");
  const std::string e = openError(makeZip("guid.fmu", {{"modelDescription.xml", xml}, {"binaries/linux64/hot_mixer.so", so}}));
  EXPECT_NE(e.find("guid.fmu: fmi2Instantiate failed: GUID does not match"), std::string::npos) << e;
}

TEST_F(FmuErrors, UnknownVariableAndTempDirRemoved) {
  std::string dir;
  {
    auto fmu = FmuSimulation::open(imp::test::hotMixerFmu());
    ASSERT_TRUE(fmu) << fmu.error().message;
    auto v = (*fmu)->variable("no_such_var");
    ASSERT_FALSE(v);
    EXPECT_NE(v.error().message.find("hot_mixer.fmu' has no variable 'no_such_var'"), std::string::npos);
    auto archive = FmuArchive::open(imp::test::hotMixerFmu());
    ASSERT_TRUE(archive);
    dir = (*archive)->unpackDir();
    EXPECT_TRUE(fs::exists(dir + "/binaries/linux64/hot_mixer.so"));
  }
  EXPECT_FALSE(fs::exists(dir)) << "the private unpack dir is removed";
}

}  // namespace
