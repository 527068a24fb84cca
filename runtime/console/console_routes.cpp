// The console's routes (docs/console.md): the API, the two streams (server-sent events of
// the timeline, the live view as multipart JPEG), the session pages, the static pages; and
// what every request passes first: the operator token off loopback, the rate limits, the
// size limit, JSON errors naming the field, the Content-Security-Policy.
#include <fcntl.h>
#include <httplib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include "runtime/console/console_server.hpp"
#include "runtime/console/session_pages.hpp"
#include "runtime/core/log.hpp"

namespace imp::console {
namespace {

constexpr const char* kCsp =
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self'; media-src 'self'; connect-src 'self'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

using console::apiError;

void jsonReply(httplib::Response& res, int status, const std::string& body) {
  res.status = status;
  res.set_content(body, "application/json");
}

bool presentsToken(const httplib::Request& req, const console::OperatorToken& token) {
  const std::string header(console::kTokenHeader);
  return req.has_header(header.c_str()) && token.matches(req.get_header_value(header.c_str()));
}

std::string errorText(int status) {
  switch (status) {
    case 413: return "request body over " + std::to_string(ConsoleServer::kMaxBody) + " bytes";
    case 404: return "no such page or API";
    case 405: return "method not allowed here";
    default: return "bad request (HTTP " + std::to_string(status) + ")";
  }
}

const char* fieldOfStatus(int status) {
  return status == 413 ? "body" : status == 404 || status == 405 ? "path" : "request";
}

// The byte ranges asked of a video of `size` bytes, put right before cpp-httplib 0.11 applies
// them: it takes a start past the end as given and answers 206 with an underflowed
// Content-Length (issue 30, hostile pass 4, case 16). A range that starts past the end is
// dropped and a last byte past it is the end (RFC 9110 §14.1.2); false when none is left,
// for a 416 (§14.4, §15.5.17). The Request is httplib's own non-const object, handed to the
// handler as const; its ranges are what it applies to the reply, so they are edited there.
bool satisfiableRanges(const httplib::Request& req, std::size_t size) {
  auto& ranges = const_cast<httplib::Request&>(req).ranges;
  if (ranges.empty()) return true;
  std::erase_if(ranges, [size](const httplib::Range& r) {
    return (r.first >= 0 && static_cast<std::size_t>(r.first) >= size) || (r.first < 0 && (r.second <= 0 || size == 0));
  });
  for (httplib::Range& r : ranges)
    if (r.first >= 0 && r.second >= 0 && static_cast<std::size_t>(r.second) >= size) r.second = -1;
  return !ranges.empty();
}

// A stream holds one of the server's threads while it lasts: counted, and refused past the limit.
struct StreamSlot {
  std::atomic<std::size_t>& count;
  bool taken = false;
  StreamSlot(std::atomic<std::size_t>& c, std::size_t limit) : count(c) { taken = ++count <= limit || (--count, false); }
};

}  // namespace

// Before any route: another host only with the token, no chunked bodies, the rate limits.
bool ConsoleServer::admit(const httplib::Request& req, httplib::Response& res) {
  if (!console::isLoopback(req.remote_addr) && !presentsToken(req, token_)) {
    jsonReply(res, 401, apiError("the console answers another host only with the operator's token", "X-IMP-Token"));
    return false;
  }
  // cpp-httplib (0.11) holds a chunked body to no size limit: 30 MB went onto the timeline
  // past the 16 KiB one (issue 30, second pass). The console's pages always send a length.
  if (req.has_header("Transfer-Encoding")) {
    jsonReply(res, 411, apiError("a request body is sent with Content-Length, not Transfer-Encoding", "Transfer-Encoding"));
    return false;
  }
  console::RateLimiter& limit = req.method == "POST" ? commands_ : requests_;
  if (!limit.allow(req.remote_addr, monotonicNowNs())) {
    jsonReply(res, 429, apiError("too many requests from " + req.remote_addr + "; slow down", "request"));
    return false;
  }
  return true;
}

void ConsoleServer::routes() {
  httplib::Server& s = *http_;
  s.new_task_queue = [] { return new httplib::ThreadPool(kMaxStreams + 8); };
  s.set_payload_max_length(kMaxBody);
  s.set_read_timeout(5, 0);
  s.set_default_headers({{"Content-Security-Policy", kCsp},
                         {"X-Content-Type-Options", "nosniff"},
                         {"Referrer-Policy", "no-referrer"},
                         {"X-Frame-Options", "DENY"},
                         {"Cache-Control", "no-store"}});
  s.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty())
      jsonReply(res, res.status, apiError(errorText(res.status), fieldOfStatus(res.status)));
  });
  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    return admit(req, res) ? httplib::Server::HandlerResponse::Unhandled : httplib::Server::HandlerResponse::Handled;
  });
  apiRoutes();
  sessionRoutes();
  streamRoutes();
  if (!s.set_mount_point("/", options_.webRoot)) log::get("console")->error("console: cannot serve {}", options_.webRoot);
}

void ConsoleServer::apiRoutes() {
  httplib::Server& s = *http_;
  s.Get("/api/status", [this](const httplib::Request&, httplib::Response& res) {
    jsonReply(res, 200, dispatch_({{"cmd", "status"}}));
  });
  s.Get("/api/whoami", [this](const httplib::Request& req, httplib::Response& res) {
    jsonReply(res, 200, json::formatJson({{"operator", presentsToken(req, token_)}}));
  });
  s.Get("/api/study", [this](const httplib::Request&, httplib::Response& res) {
    auto status = json::parseJson(dispatch_({{"cmd", "status"}}), "status");
    const std::string file = status ? json::getString(*status, "study").value_or("") : "";
    if (file.empty()) return jsonReply(res, 404, apiError("the daemon runs no study (session.study in its config)", "study"));
    auto study = console::studyForPage(file);
    if (!study) return jsonReply(res, 500, apiError("the study file does not read; see the daemon's log", "study"));
    jsonReply(res, 200, json::formatJson(*study));
  });
  s.Post("/api/request", [this](const httplib::Request& req, httplib::Response& res) {
    // Not a form's type: a page elsewhere cannot post here without a CORS preflight, which this refuses.
    // application/json, alone or with parameters ("; charset=utf-8"), not application/jsonp.
    constexpr std::string_view kJson = "application/json";
    const std::string type = req.get_header_value("Content-Type");
    if (type.rfind(kJson, 0) != 0 || (type.size() > kJson.size() && type[kJson.size()] != ';' && type[kJson.size()] != ' '))
      return jsonReply(res, 415, apiError("a request is sent as application/json", "Content-Type"));
    if (req.body.size() > kMaxBody) return jsonReply(res, 413, apiError(errorText(413), "body"));
    const console::ApiReply r = console::postRequest(req.body, presentsToken(req, token_), dispatch_);
    jsonReply(res, r.status, r.body);
  });
}

void ConsoleServer::sessionRoutes() {
  httplib::Server& s = *http_;
  s.Get("/api/sessions", [this](const httplib::Request&, httplib::Response& res) {
    jsonReply(res, 200, json::formatJson(console::listSessions(options_.outDir)));
  });
  s.Get("/api/session", [this](const httplib::Request& req, httplib::Response& res) {
    auto page = console::sessionPage(options_.outDir, req.get_param_value("study"), req.get_param_value("participant"));
    if (!page) return jsonReply(res, page.error().code == ErrorCode::NotFound ? 404 : 400,
                                apiError(page.error().message, page.error().message.substr(1, page.error().message.find('"', 1) - 1)));
    jsonReply(res, 200, json::formatJson(*page));
  });
  s.Get("/api/video", [this](const httplib::Request& req, httplib::Response& res) {
    auto path = console::sessionVideo(options_.outDir, req.get_param_value("study"), req.get_param_value("participant"),
                                      req.get_param_value("file"));
    if (!path) return jsonReply(res, path.error().code == ErrorCode::NotFound ? 404 : 400, apiError(path.error().message, "file"));
    const int fd = ::open(path->c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    struct stat st{};
    if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      if (fd >= 0) ::close(fd);
      return jsonReply(res, 404, apiError("\"file\": no such video in the session", "file"));
    }
    auto file = std::shared_ptr<int>(new int(fd), [](int* f) { ::close(*f), delete f; });
    const auto size = static_cast<std::size_t>(st.st_size);
    if (!satisfiableRanges(req, size)) {
      res.set_header("Content-Range", "bytes */" + std::to_string(size));
      return jsonReply(res, 416, apiError("Range: no byte of it lies in the video's " + std::to_string(size) + " bytes", "Range"));
    }
    res.set_content_provider(size, console::videoMimeType(*path),
                             [file](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                               std::vector<char> chunk(std::min<std::size_t>(length, 1 << 16));
                               const ssize_t n = ::pread(*file, chunk.data(), chunk.size(), static_cast<off_t>(offset));
                               return n > 0 && sink.write(chunk.data(), static_cast<std::size_t>(n));
                             });
  });
}

void ConsoleServer::streamRoutes() {
  httplib::Server& s = *http_;
  s.Get("/api/events", [this](const httplib::Request& req, httplib::Response& res) {
    auto slot = std::make_shared<StreamSlot>(streams_, kMaxStreams);
    if (!slot->taken) return jsonReply(res, 503, apiError("too many open pages", "request"));
    std::uint64_t after = feed_.sessionStart();
    if (req.has_header("Last-Event-ID")) after = std::strtoull(req.get_header_value("Last-Event-ID").c_str(), nullptr, 10);
    res.set_chunked_content_provider("text/event-stream", [this, after, slot](std::size_t, httplib::DataSink& sink) mutable {
      if (stopping_) return false;
      const auto entries = feed_.since(after, std::chrono::milliseconds(1000));
      std::string out = entries.empty() ? ": still here\n\n" : "";
      for (const console::FeedEntry& e : entries) {
        out += "id: " + std::to_string(e.index) + "\nevent: " + (e.kind == console::FeedEntry::Kind::Session ? "session" : "line") +
               "\ndata: " + e.text + "\n\n";
        after = e.index;
      }
      return sink.write(out.data(), out.size());
    }, [slot](bool) { if (slot->taken) --slot->count; });
  });
  s.Get("/api/live.mjpg", [this](const httplib::Request&, httplib::Response& res) {
    auto slot = std::make_shared<StreamSlot>(streams_, kMaxStreams);
    if (!slot->taken) return jsonReply(res, 503, apiError("too many live views", "request"));
    std::uint64_t seen = 0;
    res.set_chunked_content_provider("multipart/x-mixed-replace; boundary=impframe",
                                     [this, seen, slot](std::size_t, httplib::DataSink& sink) mutable {
      if (stopping_) return false;
      auto jpeg = live_->next(seen, std::chrono::milliseconds(1000));
      if (!jpeg) return sink.is_writable();
      seen = jpeg->seq;
      const std::string head = "--impframe\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(jpeg->bytes->size()) +
                               "\r\nX-Frame: " + std::to_string(jpeg->seq) + "\r\n\r\n";
      return sink.write(head.data(), head.size()) && sink.write(jpeg->bytes->data(), jpeg->bytes->size()) && sink.write("\r\n", 2);
    }, [slot](bool) { if (slot->taken) --slot->count; });
  });
  s.Get("/api/live.jpg", [this](const httplib::Request&, httplib::Response& res) {
    auto jpeg = live_->next(0, std::chrono::milliseconds(2000));
    if (!jpeg) return jsonReply(res, 503, apiError("no frame yet: the frame loop is not running", "request"));
    res.set_content(*jpeg->bytes, "image/jpeg");
  });
}

}  // namespace imp::console
