#include "runtime/behavior/fmu_archive.hpp"

#include <zip.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string_view>
#include <vector>

#include "runtime/core/file_write.hpp"

namespace fs = std::filesystem;

namespace imp::behavior {

namespace {

// A member name that would land outside the unpack dir is refused (zip-slip).
bool safeMemberName(const std::string& name) {
  if (name.empty() || name.front() == '/' || name.find('\\') != std::string::npos) return false;
  for (const auto& part : fs::path(name))
    if (part == "..") return false;
  return true;
}

struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};

// A model's files are kilobytes to a few hundred megabytes; a bigger claim is a broken or
// hostile archive, refused before allocating for it.
constexpr zip_uint64_t kMaxMemberBytes = 1ull << 30;

// The whole member, checked against what the central directory says of it: its size (no byte
// short, none over) and its CRC-32, so a corrupt member is refused before anything is unpacked
// further, parsed or loaded.
Result<std::string> readMember(zip_t* zip, zip_uint64_t index, const zip_stat_t& st, const std::string& label,
                               std::uintmax_t archiveBytes) {
  const std::string who = label + ": '" + st.name + "'";
  if ((st.valid & ZIP_STAT_SIZE) == 0 || st.size > kMaxMemberBytes)
    return fail(ErrorCode::InvalidArgument, who + " claims " + std::to_string(st.size) +
                                                " bytes, more than an FMU member may hold");
  if ((st.valid & ZIP_STAT_COMP_SIZE) != 0 && st.comp_size > archiveBytes)
    return fail(ErrorCode::InvalidArgument, who + " claims " + std::to_string(st.comp_size) +
                                                " compressed bytes, more than the archive holds: the archive is corrupt");
  zip_file_t* f = zip_fopen_index(zip, index, 0);
  if (f == nullptr) return fail(ErrorCode::InvalidArgument, who + " cannot be read: " + zip_strerror(zip));
  std::string data(static_cast<std::size_t>(st.size), '\0');
  const zip_int64_t got = data.empty() ? 0 : zip_fread(f, data.data(), data.size());
  // Reading on to the end is what makes libzip compare the member's CRC-32 and length with the
  // central directory: a read that stops at the declared size checks neither.
  char extra = 0;
  const zip_int64_t more = got < 0 ? 0 : zip_fread(f, &extra, 1);
  std::string why;
  if (got < 0 || more < 0) why = std::string(": ") + zip_file_strerror(f);
  else if (static_cast<zip_uint64_t>(got) != st.size) why = ": " + std::to_string(got) + " of " + std::to_string(st.size) + " bytes";
  else if (more != 0) why = ": longer than the " + std::to_string(st.size) + " bytes the archive says";
  zip_fclose(f);
  if (!why.empty()) return fail(ErrorCode::InvalidArgument, who + " is corrupt in the archive" + why);
  return data;
}

// Each member name once: with two modelDescription.xml the last one won in silence, so this
// station could run another model than other tools show for the same file (issue 30, hostile
// pass 4, case 8). Checked before anything is unpacked; names are compared as paths
// ("a//b" is "a/b"); folder entries ("x/") are skipped, they unpack to nothing.
Status checkNamesOnce(zip_t* zip, const std::string& fmuPath) {
  std::set<std::string> seen;
  const zip_int64_t count = zip_get_num_entries(zip, 0);
  for (zip_int64_t i = 0; i < count; ++i) {
    const char* name = zip_get_name(zip, static_cast<zip_uint64_t>(i), 0);
    if (name == nullptr || *name == '\0' || std::string_view(name).back() == '/') continue;
    if (!seen.insert(fs::path(name).lexically_normal().generic_string()).second)
      return fail(ErrorCode::InvalidArgument, fmuPath + ": member '" + name +
                                                  "' is in the archive twice: which one is meant is not known");
  }
  return {};
}

// RFC 3986 file URI: every byte but the unreserved ones and '/' percent-encoded, so a path
// with '%', ' ' or '#' reaches the FMU as the same path.
std::string fileUri(const std::string& absolutePath) {
  std::string uri = "file://";
  for (const unsigned char c : absolutePath) {
    if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '.' ||
        c == '_' || c == '~' || c == '/') {
      uri += static_cast<char>(c);
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      uri += buf;
    }
  }
  return uri;
}

}  // namespace

Result<std::unique_ptr<FmuArchive>> FmuArchive::open(const std::string& fmuPath) {
  const std::string label = fs::path(fmuPath).filename().string();
  std::error_code ec;
  if (!fs::is_regular_file(fmuPath, ec)) return fail(ErrorCode::NotFound, fmuPath + ": no such FMU file");
  const auto size = fs::file_size(fmuPath, ec);
  if (ec || size == 0) return fail(ErrorCode::InvalidArgument, fmuPath + ": zero-byte file, not an FMU (zip archive)");

  int zerr = 0;
  std::unique_ptr<zip_t, ZipCloser> zip(zip_open(fmuPath.c_str(), ZIP_RDONLY, &zerr));
  if (!zip) {
    zip_error_t error;
    zip_error_init_with_code(&error, zerr);
    std::string why = zip_error_strerror(&error);
    zip_error_fini(&error);
    return fail(ErrorCode::InvalidArgument, fmuPath + ": not a valid FMU zip archive (" + why + ")");
  }

  if (auto s = checkNamesOnce(zip.get(), fmuPath); !s) return std::unexpected(s.error());
  std::unique_ptr<FmuArchive> fmu(new FmuArchive());
  fmu->fmuPath_ = fmuPath;
  fmu->label_ = label;
  const fs::path tmp = fs::temp_directory_path(ec);
  if (ec) return fail(ErrorCode::Io, fmuPath + ": no temp dir to unpack into (" + ec.message() + "; check TMPDIR)");
  // Absolute, as the resource URI must be (TMPDIR may be relative).
  std::string tmpl = fs::absolute(tmp / "imp-fmu-XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr)
    return fail(ErrorCode::Io, fmuPath + ": cannot create a temp dir to unpack into in " + tmp.string());
  fmu->dir_ = tmpl;  // from here on the destructor removes it

  std::string xml;
  bool haveXml = false;
  std::set<std::string> platforms;
  const zip_int64_t count = zip_get_num_entries(zip.get(), 0);
  for (zip_int64_t i = 0; i < count; ++i) {
    zip_stat_t st;
    if (zip_stat_index(zip.get(), static_cast<zip_uint64_t>(i), 0, &st) != 0 || st.name == nullptr)
      return fail(ErrorCode::InvalidArgument, fmuPath + ": entry " + std::to_string(i) + " is unreadable");
    const std::string name = st.name;
    if (!safeMemberName(name))
      return fail(ErrorCode::InvalidArgument, fmuPath + ": member '" + name + "' points outside the archive");
    const fs::path target = fs::path(fmu->dir_) / name;
    if (name.back() == '/') {
      fs::create_directories(target, ec);
      continue;
    }
    auto data = readMember(zip.get(), static_cast<zip_uint64_t>(i), st, fmuPath, size);
    if (!data) return std::unexpected(data.error());
    fs::create_directories(target.parent_path(), ec);
    if (auto s = files::writeAtomically(target.string(), std::string_view(data->data(), data->size()), files::Sync::No); !s)
      return fail(ErrorCode::Io, fmuPath + ": cannot unpack '" + name + "' into " + fmu->dir_ + ": " + s.error().message);
    if (name == "modelDescription.xml") {
      xml = std::move(*data);
      haveXml = true;
    }
    const fs::path p(name);
    auto it = p.begin();
    if (it != p.end() && *it == "binaries" && ++it != p.end() && std::next(it) != p.end()) platforms.insert(it->string());
  }
  if (!haveXml) return fail(ErrorCode::InvalidArgument, fmuPath + ": no modelDescription.xml in the archive");

  auto model = parseModelDescription(xml, fmuPath);
  if (!model) return std::unexpected(model.error());
  fmu->model_ = std::move(*model);

  const std::string rel = std::string("binaries/") + kFmuPlatform + "/" + fmu->model_.modelIdentifier + ".so";
  fmu->binary_ = (fs::path(fmu->dir_) / rel).string();
  if (!fs::is_regular_file(fmu->binary_, ec)) {
    std::string have;
    for (const auto& p : platforms) have += (have.empty() ? "" : ", ") + p;
    return fail(ErrorCode::Unsupported, fmuPath + ": no " + rel + " in the archive: wrong platform (binaries for: " +
                                            (have.empty() ? "none" : have) + ")");
  }
  return fmu;
}

FmuArchive::~FmuArchive() {
  if (dir_.empty()) return;
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

std::string FmuArchive::resourceUri() const { return fileUri((fs::path(dir_) / "resources").string()) + "/"; }

}  // namespace imp::behavior
