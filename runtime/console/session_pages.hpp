#pragma once
// After a session (issue 28): the sessions under the daemon's --out (studies/<study>/
// sessions/<participant>/, runtime/study/README.md) and, for one of them, the lines a page
// lists - task starts and ends, errors, marks and their corrections, answers - with the
// videos beside them that a browser plays (WebM). Names come from a page: each is one plain
// path component, so nothing outside --out/studies is ever read.
#include <string>

#include "hal/result.hpp"
#include "runtime/core/json.hpp"

namespace imp::console {

// [{study, participant, status?}], newest first.
json::Json listSessions(const std::string& outDir);
// {study, participant, events: [timeline lines of the kinds above], videos: [file names]}.
Result<json::Json> sessionPage(const std::string& outDir, const std::string& study, const std::string& participant);
// The path of a session's video `file` (a *.webm or *.mp4 in its folder), or why not.
// The media type a browser plays a session video as: WebM (vp8, vp9), MP4 (h264); null for
// anything else (the MJPEG AVIs).
const char* videoMimeType(const std::string& file);

Result<std::string> sessionVideo(const std::string& outDir, const std::string& study, const std::string& participant,
                                 const std::string& file);

}  // namespace imp::console
