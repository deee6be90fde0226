// Faults of the ECU processes themselves on ubus (one greenwave-ecu per vehicle): SIGKILL and
// a restart of the same node mid-run (lockstep), and, in real time, a stall (SIGSTOP for
// 500 ms, then SIGCONT) of one node and a kill + restart of another while the platoon drives
// on. The platoon must stay safe and bus_report.json must say what happened.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tests/faults/faulted_run.hpp"

extern char** environ;

namespace {

using namespace gw::test;

TEST(EcuProcessFaults, AKilledEcuProcessIsStartedAgainAndComesBackSafe) {
  for (const char* f : {"ecu.restart=1@30", "ecu.restart=4@45"}) {
    const int node = f[12] - '0';
    const Faulted r = run(fmt::format("kill{}", node), f, 1, "ubus");
    ASSERT_EQ(r.code, 0) << f << "\n" << r.out;
    ASSERT_EQ(r.report["restarts"].size(), 1U) << f;
    const auto& x = r.report["restarts"][0];
    EXPECT_EQ(x["node"].get<int>(), node);
    EXPECT_GE(x["controlled_t_s"].get<double>(), x["t_s"].get<double>()) << f;
    EXPECT_LE(x["controlled_t_s"].get<double>(), x["t_s"].get<double>() + 0.2) << f;
    if (node == 1) {
      EXPECT_GE(x["plan_t_s"].get<double>(), x["t_s"].get<double>()) << "the leader re-plans";
    }
    // The statistics are the new process's: it started mid-run, without a planning phase.
    EXPECT_EQ(r.report["ecus"][node - 1]["timing"]["counters"]["restarts_without_plan"].get<int>(), 1) << f;
    EXPECT_TRUE(fs::exists(r.dir / "out" / "ecu" / fmt::format("gw{:02}.restart1.out", node))) << f;
    EXPECT_EQ(r.report["faults"]["injected"]["restarts"].get<int>(), 1) << f;
    EXPECT_EQ(total(r.summary, "collisions"), 0) << f;
    EXPECT_EQ(total(r.summary, "red_crossings"), 0) << f;
    for (const auto& v : r.summary["vehicles"]) EXPECT_TRUE(v["finished"].get<bool>()) << f << " " << v["index"];
    cleanup(r);
  }
}

// Last "t = <s> s" of the progress line in `text`, −1 when none yet.
double last_progress_s(const std::string& text) {
  const auto p = text.rfind("t = ");
  return p == std::string::npos ? -1.0 : std::atof(text.c_str() + p + 4);
}

TEST(EcuProcessFaults, RealTimeStallAndKillOfEcuProcessesLeaveThePlatoonSafe) {
  // Real time on ubus: node 2's process is stopped at t = 4 s for 500 ms, node 3's killed
  // and started again at t = 8 s. The run is stopped by SIGINT at t >= 14 s (the short
  // scenario lasts about 170 s in real time); its results up to there are written.
  Faulted r;
  r.dir = faulted_dir("rt_stall");
  fs::remove_all(r.dir);
  fs::create_directories(r.dir);
  const std::string out = (r.dir / "out").string(), log = (r.dir / "log").string();
  std::vector<std::string> args{GW_GREENWAVE, "run", "--scenario", GW_SHORT_SCENARIO, "--out", out, "--bus", "ubus",
                                "--clock", "realtime", "--no-plots", "--progress", "1", "--seed", "1", "--faults",
                                "ecu.stall=2@4,ecu.stall_ms=500,ecu.restart=3@8"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  pid_t host = -1;
  ASSERT_EQ(posix_spawn(&host, args[0].c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  bool past = false;
  for (int i = 0; i < 9000 && !past; ++i) {  // <= 90 s: planning + 14 s of run
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    past = last_progress_s(slurp(log)) >= 14.0;
    int st = 0;
    if (::waitpid(host, &st, WNOHANG) == host) break;  // ended by itself: a failure, shown below
  }
  ::kill(host, SIGINT);
  int st = 0;
  ::waitpid(host, &st, 0);
  read_results(r);
  ASSERT_TRUE(past) << r.out;
  EXPECT_NE(r.out.find("interrupted"), std::string::npos) << r.out;
  ASSERT_FALSE(r.report.is_null()) << r.out;
  EXPECT_EQ(r.report["clock"], "realtime");
  // The stall: 500 ms of real time without node 2, then its EcuTickDone again.
  ASSERT_EQ(r.report["stalls"].size(), 1U) << r.report["stalls"];
  const auto& s = r.report["stalls"][0];
  EXPECT_EQ(s["node"].get<int>(), 2);
  EXPECT_GE(s["stopped_ms"].get<double>(), 500.0) << s;
  EXPECT_GT(s["back_t_s"].get<double>(), s["resumed_t_s"].get<double>() - 0.02) << s;
  EXPECT_GE(s["missed_ticks"].get<int>(), 40) << s;
  // Its vehicle's driveline did not hold the last command meanwhile: it braked (watchdog).
  EXPECT_GT(r.report["ecus"][1]["command_lost_ticks"].get<int>(), 30) << r.report["ecus"][1];
  // The kill: node 3 is back under control within its start-up time.
  ASSERT_EQ(r.report["restarts"].size(), 1U) << r.report["restarts"];
  const auto& x = r.report["restarts"][0];
  EXPECT_EQ(x["node"].get<int>(), 3);
  EXPECT_GE(x["controlled_t_s"].get<double>(), x["t_s"].get<double>()) << x;
  EXPECT_LT(x["controlled_t_s"].get<double>(), x["t_s"].get<double>() + 5.0) << x;
  EXPECT_EQ(r.report["faults"]["injected"]["stalls"].get<int>(), 1);
  EXPECT_EQ(total(r.summary, "collisions"), 0) << r.summary["vehicles"];
  for (const auto& v : r.summary["vehicles"])
    if (v["min_gap_m"].is_number()) {
      EXPECT_GT(v["min_gap_m"].get<double>(), 0.5) << v["index"];
    }
  cleanup(r);
}

}  // namespace
