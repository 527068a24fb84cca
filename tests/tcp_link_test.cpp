// The TCP behaviour link end to end with the simulator peer playing the hot mixer: both byte
// orders, disconnect/reconnect with no event lost, malformed frames rejected, the raw codec.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include "runtime/behavior/json_lines.hpp"
#include "runtime/behavior/raw_codec.hpp"
#include "runtime/behavior/sim_peer.hpp"
#include "runtime/behavior/tcp_behavior.hpp"
#include "runtime/behavior/wire_layout.hpp"
#include "runtime/core/yaml_loader.hpp"
#include "tests/behavior_test_util.hpp"

namespace {

using namespace imp::behavior;
using namespace std::chrono_literals;

BehaviorConfig tcpConfig(const std::string& wire, int queue = 256) {
  const std::string yaml = "behavior:\n  kind: tcp\n  fmu: " + imp::test::hotMixerFmu() +
                           "\n  step: 0.005\n  tcp: {port: 0, queue: " + std::to_string(queue) + ", " + wire +
                           "}\n  events:\n    power: power\n    timer_plus: timer_plus\n"
                           "    speed: {variable: knob_angle, mode: set}\n"
                           "  states:\n    mode: mode\n    timer: timer\n    OR: OR\n    VEL_desired: VEL_desired\n";
  auto node = imp::config::parseYaml(yaml, "test:tcp.yaml");
  EXPECT_TRUE(node) << (node ? "" : node.error().message);
  auto cfg = parseBehaviorConfig(**node->at("behavior"));
  EXPECT_TRUE(cfg) << (cfg ? "" : cfg.error().message);
  return cfg ? *cfg : BehaviorConfig{};
}

template <class Pred>
bool waitUntil(Pred pred, std::chrono::milliseconds timeout = 5s) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return false;
}

double stateOf(Behavior& b, const std::string& name) {
  StateSnapshot s;
  if (!b.latest(s)) return std::nan("");
  return s.values[static_cast<std::size_t>(*b.stateIndex(name))];
}

// The peer on its own thread, as a separate process would run it.
struct Peer {
  Peer(const BehaviorConfig& cfg, int port, double reconnectDelay = 0.05) {
    SimPeerOptions o;
    o.port = port;
    o.reconnectDelay = reconnectDelay;
    thread = std::thread([this, cfg, o] { result = runSimPeer(cfg, o, stop); });
  }
  ~Peer() {
    stop = true;
    thread.join();
  }
  std::atomic<bool> stop{false};
  imp::Result<SimPeerStats> result = SimPeerStats{};
  std::thread thread;
};

class TcpLink : public ::testing::TestWithParam<const char*> {};

TEST_P(TcpLink, MixerThroughThePeer) {
  const auto cfg = tcpConfig(GetParam());
  auto link = TcpBehavior::create(cfg);
  ASSERT_TRUE(link) << link.error().message;
  TcpBehavior& b = **link;
  ASSERT_TRUE(b.start());
  EXPECT_EQ(b.health().state, HealthState::Disconnected);
  EXPECT_NE(b.health().reason.find("127.0.0.1:" + std::to_string(b.port())), std::string::npos);
  {
    Peer peer(cfg, b.port());
    ASSERT_TRUE(waitUntil([&] { return b.health().state == HealthState::Running && stateOf(b, "mode") == 0.0; }));
    ASSERT_TRUE(b.send("power"));
    ASSERT_TRUE(waitUntil([&] { return stateOf(b, "mode") == 1.0; }));
    ASSERT_TRUE(waitUntil([&] { return stateOf(b, "mode") == 2.0; }));
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(b.send("timer_plus"));
    ASSERT_TRUE(b.send("speed", 120.0));
    ASSERT_TRUE(waitUntil([&] { return stateOf(b, "timer") == 3.0 && stateOf(b, "VEL_desired") == 1000.0; }))
        << stateOf(b, "timer") << " " << stateOf(b, "VEL_desired");
    EXPECT_EQ(stateOf(b, "OR"), 120.0);
  }
  EXPECT_EQ(b.stats().eventsLost, 0u);
  EXPECT_EQ(b.stats().framesRejected, 0u);
  b.stop();
}

std::string wireName(const ::testing::TestParamInfo<const char*>& info) {
  static const char* const kNames[] = {"DoubleLittle", "DoubleBig", "Int32BigWithSeq", "SingleLittle", "JsonLines"};
  return kNames[info.index];
}

INSTANTIATE_TEST_SUITE_P(ByteOrders, TcpLink,
                         ::testing::Values("element: double, byte_order: little", "element: double, byte_order: big",
                                           "element: int32, byte_order: big, seq_element: true",
                                           "element: single, byte_order: little", "format: jsonl"),
                         wireName);

TEST(TcpLinkReconnect, EventsRaisedWhileDisconnectedAreDeliveredOnReconnect) {
  const auto cfg = tcpConfig("element: double, byte_order: little, seq_element: true");
  auto link = TcpBehavior::create(cfg);
  ASSERT_TRUE(link) << link.error().message;
  TcpBehavior& b = **link;
  ASSERT_TRUE(b.start());
  Peer peer(cfg, b.port(), 0.5);  // a slow reconnect leaves time to press while disconnected
  ASSERT_TRUE(waitUntil([&] { return b.health().state == HealthState::Running; }));
  ASSERT_TRUE(b.send("power"));
  ASSERT_TRUE(waitUntil([&] { return stateOf(b, "mode") == 2.0; }));
  b.forceDisconnect();
  ASSERT_TRUE(waitUntil([&] { return b.health().state == HealthState::Disconnected; }));
  std::uint64_t lastSeq = 0;
  for (int k = 0; k < 5; ++k) lastSeq = *b.send("timer_plus");
  ASSERT_TRUE(waitUntil([&] { return b.health().state == HealthState::Running; }));
  ASSERT_TRUE(waitUntil([&] { return stateOf(b, "timer") == 5.0; })) << stateOf(b, "timer");
  StateSnapshot s;
  ASSERT_TRUE(b.latest(s));
  EXPECT_EQ(s.lastEventSeq, lastSeq) << "the peer echoes the newest event it applied";
  const auto st = b.stats();
  EXPECT_EQ(st.eventsLost, 0u);
  EXPECT_EQ(st.eventsSent, 6u);
  EXPECT_EQ(st.eventsDelivered, 6u);
}

int connectRaw(int port) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  return fd;
}

// Reads until the server closes (true) or the timeout passes (false).
bool closedByServer(int fd, int timeoutMs = 3000) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
  std::uint8_t buf[256];
  while (std::chrono::steady_clock::now() < end) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) return true;
  }
  return false;
}

TEST(TcpLinkFrames, MalformedFramesCloseThatConnectionOnly) {
  const auto cfg = tcpConfig("element: double, byte_order: little");
  auto link = TcpBehavior::create(cfg);
  ASSERT_TRUE(link);
  TcpBehavior& b = **link;
  ASSERT_TRUE(b.start());
  const RawFormat raw = cfg.tcp.raw;

  const int bad = connectRaw(b.port());
  std::vector<double> nanFrame{0, std::nan(""), 0, 0};
  std::vector<std::uint8_t> bytes(raw.frameBytes(4));
  std::memcpy(bytes.data(), nanFrame.data(), bytes.size());  // raw NaN bytes: encodeFrame would zero them
  ASSERT_EQ(::send(bad, bytes.data(), bytes.size(), 0), static_cast<ssize_t>(bytes.size()));
  EXPECT_TRUE(closedByServer(bad)) << "a malformed frame closes its connection";
  ::close(bad);
  ASSERT_TRUE(waitUntil([&] { return b.stats().framesRejected == 1; }));

  const int partial = connectRaw(b.port());
  ASSERT_EQ(::send(partial, "abc", 3, 0), 3);
  ::close(partial);  // mid-frame close: logged, nothing published

  const int good = connectRaw(b.port());
  std::vector<double> frame{2, 42, 90, 500};
  encodeFrame(raw, frame, bytes.data());
  ASSERT_EQ(::send(good, bytes.data(), bytes.size(), 0), static_cast<ssize_t>(bytes.size()));
  ASSERT_TRUE(waitUntil([&] { return stateOf(b, "timer") == 42.0; }));
  EXPECT_EQ(stateOf(b, "mode"), 2.0);
  EXPECT_EQ(b.health().state, HealthState::Running);
  ::close(good);
  b.stop();
}

TEST(TcpLinkFrames, OverflowWhileDisconnectedDropsTheOldestCounted) {
  const auto cfg = tcpConfig("element: double, byte_order: little", 4);
  auto link = TcpBehavior::create(cfg);
  ASSERT_TRUE(link);
  TcpBehavior& b = **link;
  ASSERT_TRUE(b.start());
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(b.send("power"));
  ASSERT_TRUE(waitUntil([&] { return b.stats().eventsLost == 6; })) << b.stats().eventsLost;
  const int fd = connectRaw(b.port());
  std::vector<std::uint8_t> bytes(cfg.tcp.raw.frameBytes(3));
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::recv(fd, bytes.data() + got, bytes.size() - got, 0);
    ASSERT_GT(n, 0);
    got += static_cast<std::size_t>(n);
  }
  std::vector<double> events(3);
  ASSERT_TRUE(decodeFrame(cfg.tcp.raw, bytes.data(), events));
  EXPECT_EQ(events[0], 4.0) << "the four newest presses of the bounded queue";
  ::close(fd);
  b.stop();
}

TEST(TcpLinkFrames, JsonLinesMalformedAndOversizedLinesAreRejected) {
  const auto cfg = tcpConfig("format: jsonl");
  auto link = TcpBehavior::create(cfg);
  ASSERT_TRUE(link);
  TcpBehavior& b = **link;
  ASSERT_TRUE(b.start());
  const int good = connectRaw(b.port());
  const std::string line = "{\"seq\": 7, \"state\": {\"mode\": 2, \"timer\": 42, \"unknown\": 1}}\n";
  ASSERT_EQ(::send(good, line.data(), line.size(), 0), static_cast<ssize_t>(line.size()));
  ASSERT_TRUE(waitUntil([&] { return stateOf(b, "timer") == 42.0; }));
  StateSnapshot s;
  ASSERT_TRUE(b.latest(s));
  EXPECT_EQ(s.lastEventSeq, 7u);
  EXPECT_TRUE(std::isnan(stateOf(b, "OR"))) << "a state no line named yet";
  const std::string bad = "{\"state\": {\"mode\": oops}}\n";
  ASSERT_EQ(::send(good, bad.data(), bad.size(), 0), static_cast<ssize_t>(bad.size()));
  EXPECT_TRUE(closedByServer(good));
  ::close(good);
  const int big = connectRaw(b.port());
  const std::string endless(kMaxJsonLine + 100, ' ');
  ::send(big, endless.data(), endless.size(), MSG_NOSIGNAL);
  EXPECT_TRUE(closedByServer(big)) << "a line over the limit closes the connection";
  ::close(big);
  ASSERT_TRUE(waitUntil([&] { return b.stats().framesRejected == 2; })) << b.stats().framesRejected;
  b.stop();
}

TEST(JsonLines, EncodeAndParse) {
  const std::vector<std::string> names{"power", "a\"b"};
  const double values[] = {3, 0.5};
  const std::string line = encodeJsonLine("events", 12, names, values);
  EXPECT_EQ(line, "{\"seq\":12,\"events\":{\"power\":3,\"a\\\"b\":0.5}}\n");
  auto back = parseJsonLine(line, "events");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->seq, 12.0);
  ASSERT_EQ(back->values.size(), 2u);
  EXPECT_EQ(back->values[1].first, "a\"b");
  EXPECT_EQ(back->values[1].second, 0.5);
  auto bad = parseJsonLine("{\"state\": {\"x\": oops}}", "state");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("JSON line: byte 16: "), std::string::npos) << bad.error().message;
  // Well-formed JSON of the wrong type has no offset worth giving: the key says where.
  auto wrongType = parseJsonLine("{\"state\": {\"x\": [1]}}", "state");
  ASSERT_FALSE(wrongType);
  EXPECT_NE(wrongType.error().message.find("state.x: expected a number, true, false or null, not an array"),
            std::string::npos)
      << wrongType.error().message;
  auto mixed = parseJsonLine(R"({"note": ["any", {"thing": 1}], "state": {"z": true, "a": null, "m": 2}})", "state");
  ASSERT_TRUE(mixed) << mixed.error().message;
  ASSERT_EQ(mixed->values.size(), 2u) << "null leaves a state unchanged";
  EXPECT_EQ(mixed->values[0], (std::pair<std::string, double>("z", 1.0))) << "in line order, true as 1";
  EXPECT_EQ(mixed->values[1], (std::pair<std::string, double>("m", 2.0)));
  EXPECT_FALSE(mixed->seq);
  EXPECT_FALSE(parseJsonLine("{\"state\": 3}", "state"));
  EXPECT_FALSE(parseJsonLine("[1, 2]", "state"));
  EXPECT_FALSE(parseJsonLine("{\"seq\": 1}", "state"));
  EXPECT_FALSE(parseJsonLine("{} trailing", "state"));
}

TEST(RawCodec, ByteOrdersTypesAndClamping) {
  std::uint8_t out[8];
  const double one[] = {1.0};
  encodeFrame({ElementType::Double, ByteOrder::Big}, one, out);
  EXPECT_EQ(out[0], 0x3F);
  EXPECT_EQ(out[1], 0xF0);
  EXPECT_EQ(out[7], 0x00);
  encodeFrame({ElementType::Double, ByteOrder::Little}, one, out);
  EXPECT_EQ(out[7], 0x3F);
  EXPECT_EQ(out[6], 0xF0);
  const double v258[] = {258.0};
  encodeFrame({ElementType::Int32, ByteOrder::Big}, v258, out);
  EXPECT_EQ((std::vector<int>{out[0], out[1], out[2], out[3]}), (std::vector<int>{0, 0, 1, 2}));
  const double big[] = {300.0, -5.0};
  encodeFrame({ElementType::Uint8, ByteOrder::Little}, big, out);
  EXPECT_EQ(out[0], 255);
  EXPECT_EQ(out[1], 0);
  double back[1];
  encodeFrame({ElementType::Single, ByteOrder::Big}, one, out);
  ASSERT_TRUE(decodeFrame({ElementType::Single, ByteOrder::Big}, out, back));
  EXPECT_EQ(back[0], 1.0);
  const std::uint8_t nanBig[8] = {0x7F, 0xF8, 0, 0, 0, 0, 0, 0};
  auto bad = decodeFrame({ElementType::Double, ByteOrder::Big}, nanBig, back);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("element 1 of 1 (counted from 1) is not a finite number"), std::string::npos)
      << bad.error().message;
}

TEST(TcpLinkConfig, BadWireSettingsNameTheKey) {
  auto node = imp::config::parseYaml("behavior:\n  kind: tcp\n  tcp: {element: float64}\n  states: {mode: mode}\n",
                                     "test:tcp.yaml");
  ASSERT_TRUE(node);
  auto cfg = parseBehaviorConfig(**node->at("behavior"));
  ASSERT_FALSE(cfg);
  EXPECT_NE(cfg.error().message.find("behavior.tcp.element: unknown element type 'float64'"), std::string::npos)
      << cfg.error().message;
  auto node2 = imp::config::parseYaml("behavior:\n  kind: tcp\n  tcp: {bind: localhost, byte_order: big}\n  states: {mode: mode}\n",
                                      "test:tcp.yaml");
  auto cfg2 = parseBehaviorConfig(**node2->at("behavior"));
  ASSERT_TRUE(cfg2);
  auto link = TcpBehavior::create(*cfg2);
  ASSERT_TRUE(link);
  auto started = (*link)->start();
  ASSERT_FALSE(started);
  EXPECT_NE(started.error().message.find("'localhost' is not an IPv4 address"), std::string::npos);
}

// The traps a model built with the Instrument Control Toolbox defaults fell into.
BehaviorConfig declaredConfig(const std::string& wire) {
  const std::string yaml = "behavior:\n  kind: tcp\n  tcp: {port: 0, " + wire +
                           "}\n  events: {power: power}\n  states:\n"
                           "    mode: {variable: mode, type: integer, range: [0, 2]}\n"
                           "    md: {variable: md, type: integer, range: [-1, 9]}\n"
                           "    colon: {variable: colon, type: boolean}\n"
                           "    OR: {variable: OR, type: real, range: [0, 300], unit: deg}\n";
  auto node = imp::config::parseYaml(yaml, "test:link.yaml");
  EXPECT_TRUE(node);
  auto cfg = parseBehaviorConfig(**node->at("behavior"));
  EXPECT_TRUE(cfg) << (cfg ? "" : cfg.error().message);
  return cfg ? *cfg : BehaviorConfig{};
}

std::unique_ptr<TcpBehavior> startedLink(const BehaviorConfig& cfg) {
  auto link = TcpBehavior::create(cfg);
  EXPECT_TRUE(link) << (link ? "" : link.error().message);
  if (!link || !(*link)->start()) return nullptr;
  return std::move(*link);
}

void sendFrame(int fd, const RawFormat& raw, const std::vector<double>& values) {
  std::vector<std::uint8_t> bytes(raw.frameBytes(values.size()));
  encodeFrame(raw, values, bytes.data());
  ASSERT_EQ(::send(fd, bytes.data(), bytes.size(), 0), static_cast<ssize_t>(bytes.size()));
}

TEST(SimulinkTraps, TheByteOrderMustBeSaid) {
  auto node = imp::config::parseYaml("behavior:\n  kind: tcp\n  tcp: {port: 25000}\n  states: {mode: mode}\n",
                                     "test:link.yaml");
  ASSERT_TRUE(node);
  auto cfg = parseBehaviorConfig(**node->at("behavior"));
  ASSERT_FALSE(cfg);
  EXPECT_NE(cfg.error().message.find("behavior.tcp: byte_order is required for raw frames: 'big' (the default of "
                                     "Simulink's TCP/IP Send and Receive blocks)"),
            std::string::npos)
      << cfg.error().message;
  auto none = imp::config::parseYaml("behavior:\n  kind: tcp\n  states: {mode: mode}\n", "test:link.yaml");
  ASSERT_FALSE(parseBehaviorConfig(**none->at("behavior")));
}

TEST(SimulinkTraps, AWrongByteOrderIsReportedNamingTheLayout) {
  const auto cfg = declaredConfig("element: double, byte_order: big");
  auto link = startedLink(cfg);
  ASSERT_TRUE(link);
  TcpBehavior& b = *link;
  const int fd = connectRaw(b.port());
  sendFrame(fd, {ElementType::Double, ByteOrder::Little}, {2, 3, 1, 120});  // the model's blocks set to little
  ASSERT_TRUE(waitUntil([&] { return b.stats().framesImplausible == 1; })) << b.stats().framesImplausible;
  sendFrame(fd, cfg.tcp.raw, {2, 3, 1, 120});  // now as the prototype says
  ASSERT_TRUE(waitUntil([&] { return stateOf(b, "OR") == 120.0; }));
  EXPECT_EQ(b.stats().framesImplausible, 1u) << "a right frame is not counted";
  ::close(fd);
  b.stop();
}

TEST(SimulinkTraps, ValuesOutsideTheirDeclarationAreCounted) {
  const auto cfg = declaredConfig("element: double, byte_order: big");
  auto link = startedLink(cfg);
  ASSERT_TRUE(link);
  TcpBehavior& b = *link;
  const int fd = connectRaw(b.port());
  sendFrame(fd, cfg.tcp.raw, {2, 12, 1, 0});    // a digit of 12
  sendFrame(fd, cfg.tcp.raw, {1, 3, 0.5, 0});   // a boolean of 0.5
  sendFrame(fd, cfg.tcp.raw, {1.5, 3, 1, 0});   // a mode of 1.5
  ASSERT_TRUE(waitUntil([&] { return b.stats().framesImplausible == 3; })) << b.stats().framesImplausible;
  ::close(fd);
  b.stop();
}

TEST(SimulinkTraps, AFrameOneElementTooLongIsSuspected) {
  const auto cfg = declaredConfig("element: double, byte_order: big");
  auto link = startedLink(cfg);
  ASSERT_TRUE(link);
  TcpBehavior& b = *link;
  const int fd = connectRaw(b.port());
  for (int k = 0; k < 4; ++k) {  // five elements where the prototype declares four, one send each
    sendFrame(fd, cfg.tcp.raw, {1, 3, 1, 0, 7});
    std::this_thread::sleep_for(30ms);  // each its own burst, as a model sends one frame a step
  }
  ASSERT_TRUE(waitUntil([&] { return b.stats().suspectedElements != 0; }));
  EXPECT_EQ(b.stats().suspectedElements, 5u);
  ::close(fd);
  b.stop();
}

TEST(SimulinkTraps, AnElementTypeThatCannotCarryTheRangeIsRefusedAtLoad) {
  auto node = imp::config::parseYaml("behavior:\n  kind: tcp\n  tcp: {element: uint8, byte_order: big}\n"
                                     "  states:\n    md: {variable: md, type: integer, range: [-1, 9]}\n",
                                     "test:link.yaml");
  ASSERT_TRUE(node);
  auto cfg = parseBehaviorConfig(**node->at("behavior"));
  ASSERT_FALSE(cfg);
  EXPECT_NE(cfg.error().message.find("test:link.yaml:5: behavior.states.md: the range [-1, 9] does not fit uint8 "
                                     "(0..255); use a wider `tcp.element`"),
            std::string::npos)
      << cfg.error().message;
  auto counter = imp::config::parseYaml("behavior:\n  kind: tcp\n  tcp: {element: uint8, byte_order: big}\n"
                                        "  events: {power: {variable: power, mode: add}}\n  states: {mode: mode}\n",
                                        "test:link.yaml");
  auto c = parseBehaviorConfig(**counter->at("behavior"));
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("a uint8 element stops at 255"), std::string::npos) << c.error().message;
  auto angle = imp::config::parseYaml("behavior:\n  kind: tcp\n  tcp: {element: int32, byte_order: big}\n"
                                      "  states: {OR: {variable: OR, type: real, range: [0, 300]}}\n",
                                      "test:link.yaml");
  EXPECT_FALSE(parseBehaviorConfig(**angle->at("behavior")));  // a real value in int32
}

TEST(SimulinkTraps, TheLayoutNumbersElementsFromOne) {
  const auto cfg = declaredConfig("element: double, byte_order: big");
  const WireLayout layout = wireLayout(cfg);
  ASSERT_EQ(layout.states.rows.size(), 4u);
  EXPECT_EQ(layout.states.rows[0].element, 1);
  EXPECT_EQ(layout.states.frameBytes, 32u);
  EXPECT_EQ(layout.events.frameBytes, 8u);
  const std::string table = layoutTable(layout);
  EXPECT_NE(table.find("raw: double, big-endian"), std::string::npos) << table;
  EXPECT_NE(table.find("4    OR"), std::string::npos) << table;
  EXPECT_NE(table.find("[0, 300]"), std::string::npos) << table;
  EXPECT_NE(table.find("24-31"), std::string::npos) << table;
  EXPECT_EQ(frameSummary(cfg, layout.states), "4 elements of double, big-endian, 32 bytes per frame");
}

TEST(TcpLinkRobustness, IdleConnectionsDoNotLockTheModelOut) {
  const auto cfg = declaredConfig("element: double, byte_order: big");
  auto link = startedLink(cfg);
  ASSERT_TRUE(link);
  TcpBehavior& b = *link;
  std::vector<int> idle;
  for (std::size_t k = 0; k < TcpBehavior::kMaxClients; ++k) idle.push_back(connectRaw(b.port()));
  ASSERT_TRUE(waitUntil([&] { return b.stats().connections == TcpBehavior::kMaxClients; }));
  const int model = connectRaw(b.port());  // the real peer, after every slot was taken
  sendFrame(model, cfg.tcp.raw, {2, 3, 1, 120});
  ASSERT_TRUE(waitUntil([&] { return stateOf(b, "OR") == 120.0; })) << "the model was locked out";
  EXPECT_TRUE(closedByServer(idle.front())) << "the oldest idle connection made room";
  for (int fd : idle) ::close(fd);
  ::close(model);
  b.stop();
}

// Issue 30: 16 clients that each sent one byte held every slot for the whole run (a byte
// made them not idle) and the model was locked out. The model gets a slot at once, and a
// client stuck mid-frame is dropped after kPartialFrameTimeoutNs; no stray is a model.
TEST(TcpLinkRobustness, ClientsStuckMidFrameDoNotLockTheModelOut) {
  const auto cfg = declaredConfig("element: double, byte_order: big");
  auto link = startedLink(cfg);
  ASSERT_TRUE(link);
  TcpBehavior& b = *link;
  std::vector<int> strays;
  for (std::size_t k = 0; k < TcpBehavior::kMaxClients; ++k) {
    strays.push_back(connectRaw(b.port()));
    ASSERT_EQ(::send(strays.back(), "x", 1, MSG_NOSIGNAL), 1);
  }
  ASSERT_TRUE(waitUntil([&] { return b.stats().connections == TcpBehavior::kMaxClients; }));
  EXPECT_EQ(b.stats().steps, 0u) << "no stray sent a frame: stats.json says model_connected: false";
  const int model = connectRaw(b.port());
  sendFrame(model, cfg.tcp.raw, {2, 3, 1, 120});
  ASSERT_TRUE(waitUntil([&] { return stateOf(b, "OR") == 120.0; })) << "the model was locked out";
  EXPECT_TRUE(closedByServer(strays.front())) << "the oldest stuck connection made room";
  const int timeoutMs = static_cast<int>(TcpBehavior::kPartialFrameTimeoutNs / 1'000'000) + 2000;
  for (std::size_t k = 1; k < strays.size(); ++k)
    EXPECT_TRUE(closedByServer(strays[k], timeoutMs)) << "stray " << k << " stuck mid-frame is dropped";
  sendFrame(model, cfg.tcp.raw, {2, 3, 1, 130});
  EXPECT_TRUE(waitUntil([&] { return stateOf(b, "OR") == 130.0; })) << "the model stays connected";
  for (int fd : strays) ::close(fd);
  ::close(model);
  b.stop();
}

TEST(TcpLinkRobustness, RandomBytesAreNotTakenAsProductState) {
  const auto cfg = declaredConfig("element: double, byte_order: big");
  auto link = startedLink(cfg);
  ASSERT_TRUE(link);
  TcpBehavior& b = *link;
  const int stray = connectRaw(b.port());
  std::mt19937 rng(3);
  std::vector<std::uint8_t> noise(100 * 1024);
  for (auto& byte : noise) byte = static_cast<std::uint8_t>(rng());
  (void)::send(stray, noise.data(), noise.size(), MSG_NOSIGNAL);
  EXPECT_TRUE(closedByServer(stray)) << "a client sending noise is dropped";
  ::close(stray);
  EXPECT_TRUE(std::isnan(stateOf(b, "mode"))) << "no noise frame was shown as state";
  EXPECT_GE(b.stats().framesImplausible + b.stats().framesRejected, 1u);
  b.stop();
}

}  // namespace
