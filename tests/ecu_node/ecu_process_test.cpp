// greenwave-ecu as a separate process on the user-space bus, with this test as the host:
// Hold ticks until the ECU reports ready, Run ticks answered in order, Stop → exit 0, the
// stats line printed and every frame in its candump trace.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hal/ringbus/ubus.hpp"
#include "tests/ecu_node/test_host.hpp"

extern char** environ;

namespace gw::fw {
namespace {

std::string source_dir() {
  const char* s = std::getenv("GREENWAVE_SOURCE_DIR");
  return s != nullptr ? s : ".";
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Waits up to timeout for a frame with `id` on the host port; the frames seen go to `seen`.
bool wait_for(hal::CanPort& port, std::uint32_t id, std::vector<hal::CanFrame>& seen, int timeout_ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  hal::CanFrame f;
  while (std::chrono::steady_clock::now() < end) {
    if (port.receive(f, 10'000) != hal::Status::ok) continue;
    seen.push_back(f);
    if (f.id == id) return true;
  }
  return false;
}

pid_t spawn_ecu(std::vector<std::string> args, const std::string& out) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

// Real time: the ECU releases itself every 10 ms (no SimSync needed); Hold until a plan
// arrives; Stop ends it. Only behaviour is asserted, never timing.
TEST(EcuProcess, RealtimeReleasesWithoutSyncAndStops) {
  const std::string ch = "gwtest-ecu-rt-" + std::to_string(::getpid());
  std::string err;
  auto host = hal::open_ubus_port(ch, err);
  ASSERT_NE(host, nullptr) << err;
  const std::string out = ::testing::TempDir() + "/ecu_process_rt_" + std::to_string(::getpid()) + ".out";
  const pid_t pid = spawn_ecu({GREENWAVE_ECU_EXE, "--scenario", source_dir() + "/tests/ecu_node/short_route.toml",
                               "--node", "2", "--bus", "ubus:" + ch, "--clock", "realtime", "--host-timeout", "5"},
                              out);
  ASSERT_GT(pid, 0);
  std::vector<hal::CanFrame> seen;
  int done = 0;
  // Wait for 5 answers; the ECU's own releases produce them (the host sends nothing yet).
  for (int i = 0; i < 500 && done < 5; ++i) {
    if (wait_for(*host, dbc::EcuTickDone::kId, seen, 20)) ++done;
  }
  EXPECT_EQ(done, 5);
  for (const auto& st : test::unpack_all<dbc::EcuStatus>(seen)) {
    EXPECT_EQ(st.mode, dbc::Mode::standby);  // node 2 waits for its predecessor's plan
    EXPECT_EQ(st.node_id, 2U);
  }
  // Stop until it has exited (the first Stop may race its joining the bus).
  int status = 0;
  pid_t w = 0;
  for (int i = 0; i < 500 && w == 0; ++i) {
    ASSERT_EQ(host->send(test::sim_sync_frame(0, dbc::SimSyncCommand::stop)), hal::Status::ok);
    std::vector<hal::CanFrame> ignore;
    (void)wait_for(*host, 0xFFFF, ignore, 10);
    w = ::waitpid(pid, &status, WNOHANG);
  }
  ASSERT_EQ(w, pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const std::string text = read_file(out);
  EXPECT_NE(text.find("realtime clock"), std::string::npos) << text;
  EXPECT_NE(text.find("run 0)"), std::string::npos) << text;
  (void)hal::ubus_remove(ch);
}

TEST(EcuProcess, LockstepOverUbusHoldRunStop) {
  const std::string ch = "gwtest-ecu-" + std::to_string(::getpid());
  std::string err;
  auto host = hal::open_ubus_port(ch, err);
  ASSERT_NE(host, nullptr) << err;
  FrameEncoder enc;
  const std::string dir = ::testing::TempDir();
  const std::string trace = dir + "/ecu_process_test_" + std::to_string(::getpid()) + ".log";
  const std::string out = dir + "/ecu_process_test_" + std::to_string(::getpid()) + ".out";
  const std::string scen = source_dir() + "/tests/ecu_node/short_route.toml";
  const std::string uri = "ubus:" + ch;
  const pid_t pid = spawn_ecu({GREENWAVE_ECU_EXE, "--scenario", scen, "--node", "1", "--bus", uri, "--clock",
                               "lockstep", "--trace", trace, "--host-timeout", "5"},
                              out);
  ASSERT_GT(pid, 0);

  auto sync = [&](std::uint32_t tick, dbc::SimSyncCommand cmd) {
    ASSERT_EQ(host->send(test::sim_sync_frame(tick, cmd)), hal::Status::ok);
  };
  auto state = [&](double s) {
    dbc::VehicleState m;
    m.position = s;
    hal::CanFrame f;
    ASSERT_EQ(enc.encode(m, f), dbc::Status::ok);
    ASSERT_EQ(host->send(f), hal::Status::ok);
  };

  // Until the process has joined the bus, Hold ticks go unanswered: repeat tick 0.
  std::vector<hal::CanFrame> seen;
  bool joined = false;
  for (int attempt = 0; attempt < 200 && !joined; ++attempt) {
    state(0.0);
    sync(0, dbc::SimSyncCommand::hold);
    joined = wait_for(*host, dbc::EcuTickDone::kId, seen, 50);
  }
  ASSERT_TRUE(joined) << "greenwave-ecu did not answer";
  std::uint32_t h = 1;
  bool ready = false;
  for (; h < 2000 && !ready; ++h) {
    state(0.0);
    sync(h, dbc::SimSyncCommand::hold);
    seen.clear();
    ASSERT_TRUE(wait_for(*host, dbc::EcuTickDone::kId, seen, 5000)) << "hold tick " << h;
    for (const auto& st : test::unpack_all<dbc::EcuStatus>(seen)) ready = st.mode == dbc::Mode::dp_tracking;
    EXPECT_EQ(test::unpack_all<dbc::EcuTickDone>(seen).back().tick, h);
  }
  ASSERT_TRUE(ready);
  for (std::uint32_t n = 0; n < 50; ++n) {
    state(0.0);
    sync(n, dbc::SimSyncCommand::run);
    seen.clear();
    ASSERT_TRUE(wait_for(*host, dbc::EcuTickDone::kId, seen, 5000)) << "run tick " << n;
    const auto done = test::unpack_all<dbc::EcuTickDone>(seen);
    EXPECT_EQ(done.back().tick, n);
    EXPECT_EQ(done.back().node_id, 1U);
    const auto cmd = test::unpack_all<dbc::SpeedCommand>(seen);
    ASSERT_EQ(cmd.size(), 1U);
    EXPECT_EQ(cmd[0].mode, dbc::Mode::dp_tracking);
  }
  sync(50, dbc::SimSyncCommand::stop);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const std::string stdout_text = read_file(out);
  EXPECT_NE(stdout_text.find("RAM: EcuNode"), std::string::npos) << stdout_text;
  EXPECT_NE(stdout_text.find("run 50)"), std::string::npos) << stdout_text;
  // The trace holds every frame the ECU saw and sent: 50 Run-tick EcuTickDone lines at least.
  const std::string log = read_file(trace);
  std::size_t done_lines = 0;
  for (std::size_t p = log.find(" 011#"); p != std::string::npos; p = log.find(" 011#", p + 1)) ++done_lines;
  EXPECT_GE(done_lines, 50U + h - 1);
  EXPECT_NE(log.find(" 200#"), std::string::npos);
  (void)hal::ubus_remove(ch);
}

// SIGTERM: the ECU finishes its tick, flushes the trace, prints its stats and exits 128 + 15.
TEST(EcuProcess, SigtermFlushesTraceAndExits143) {
  const std::string ch = "gwtest-ecu-term-" + std::to_string(::getpid());
  std::string err;
  auto host = hal::open_ubus_port(ch, err);
  ASSERT_NE(host, nullptr) << err;
  const std::string base = ::testing::TempDir() + "/ecu_process_term_" + std::to_string(::getpid());
  const pid_t pid = spawn_ecu({GREENWAVE_ECU_EXE, "--scenario", source_dir() + "/tests/ecu_node/short_route.toml",
                               "--node", "2", "--bus", "ubus:" + ch, "--trace", base + ".log"},
                              base + ".out");
  ASSERT_GT(pid, 0);
  std::vector<hal::CanFrame> seen;
  int answered = 0;
  for (std::uint32_t h = 0; h < 400 && answered < 3; ++h) {
    ASSERT_EQ(host->send(test::sim_sync_frame(h, dbc::SimSyncCommand::hold)), hal::Status::ok);
    if (wait_for(*host, dbc::EcuTickDone::kId, seen, 50)) ++answered;
  }
  ASSERT_EQ(answered, 3);
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143);
  const std::string log = read_file(base + ".log");
  std::size_t done_lines = 0;
  for (std::size_t p = log.find(" 011#"); p != std::string::npos; p = log.find(" 011#", p + 1)) ++done_lines;
  EXPECT_GE(done_lines, 3U);  // every answered tick is in the flushed trace
  EXPECT_NE(read_file(base + ".out").find("greenwave-ecu node 2: ticks"), std::string::npos);
  (void)hal::ubus_remove(ch);
}

}  // namespace
}  // namespace gw::fw
