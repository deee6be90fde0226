// The platoon-aware leader plan over the bus (docs/platoon_leader.md): the short route of
// tests/strategy/platoon_short.toml with 6 greenwave-ecu processes on ubus. The rounds run on
// the ECUs (PlatoonRound / PlatoonReport frames, relayed by the host); the result equals the
// in-process run over the same frames, and all six pass the light in green.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

extern char** environ;

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// greenwave run on the platoon test scenario; returns the exit code, output in dir/out.
int run(const fs::path& dir, const std::vector<std::string>& extra) {
  fs::remove_all(dir);
  fs::create_directories(dir / "ubus");
  std::vector<std::string> a{GW_GREENWAVE, "run", "--scenario", GW_PLATOON_SCENARIO, "--out", (dir / "out").string(),
                             "--no-plots", "--deterministic"};
  a.insert(a.end(), extra.begin(), extra.end());
  ::setenv("GREENWAVE_UBUS_DIR", (dir / "ubus").c_str(), 1);
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, (dir / "stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, (dir / "stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

// Frames with this identifier in a candump log ("(t) iface ID#data").
int count_id(const std::string& log, const std::string& id) {
  int n = 0;
  for (std::size_t p = log.find(" " + id + "#"); p != std::string::npos; p = log.find(" " + id + "#", p + 1)) ++n;
  return n;
}

}  // namespace

TEST(PlatoonBus, UbusEcusKeepTheSixTogetherAndMatchTheInprocRun) {
  const fs::path base = fs::temp_directory_path() / fmt::format("gw_platoon_bus_{}", ::getpid());
  ASSERT_EQ(run(base / "ubus_run", {"--bus", "ubus", "--ecu-binary", GW_ECU_BINARY}), 0)
      << slurp(base / "ubus_run" / "stderr");
  ASSERT_EQ(run(base / "inproc_run", {"--bus", "inproc"}), 0) << slurp(base / "inproc_run" / "stderr");
  const auto a = nlohmann::json::parse(slurp(base / "ubus_run" / "out" / "summary.json"));
  const auto b = nlohmann::json::parse(slurp(base / "inproc_run" / "out" / "summary.json"));
  ASSERT_EQ(a["vehicles"].size(), 6U);
  EXPECT_EQ(a["vehicles"], b["vehicles"]);
  for (const auto& v : a["vehicles"]) {
    SCOPED_TRACE(v["decision"].get<std::string>());
    EXPECT_EQ(v["role"], v["index"] == 1 ? "leader" : "follower");
    EXPECT_EQ(v["red_crossings"], 0);
    EXPECT_EQ(v["stops"], 0);
    EXPECT_EQ(v["collisions"], 0);
  }
  const std::string lead = a["vehicles"][0]["decision"];
  EXPECT_NE(lead.find("keeps vehicles 1-6 together"), std::string::npos) << lead;
  EXPECT_NE(lead.find("2 rounds"), std::string::npos) << lead;
  // On the wire: vehicle 2's channel carries its reports to the host (0x622) and the rounds'
  // headers from the host (0x621); the leader's channel the reports relayed to it (0x623):
  // per round one frame per follower (one light).
  const std::string gw01 = slurp(base / "ubus_run" / "out" / "can" / "gw01.log");
  const std::string gw02 = slurp(base / "ubus_run" / "out" / "can" / "gw02.log");
  EXPECT_EQ(count_id(gw01, "623"), 2 * 5);
  EXPECT_EQ(count_id(gw01, "620"), 2 + 1);  // two candidate headers, one commit
  EXPECT_EQ(count_id(gw02, "622"), 2 * 5);  // its own and the four behind it, per round
  EXPECT_EQ(count_id(gw02, "621"), 2 + 1);
  if (!::testing::Test::HasFailure()) fs::remove_all(base);
}
