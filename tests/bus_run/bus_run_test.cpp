// `greenwave run --bus …` end to end: the ubus run with one ECU process per vehicle
// against the in-process run, trace determinism, and the fault paths. Every run uses its own
// GREENWAVE_UBUS_DIR, so parallel tests never share a channel.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct RunOut {
  int code = -1;
  std::string out, err;
  fs::path dir;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / fmt::format("gw_bus_run_{}_{}", name, ::getpid());
  fs::remove_all(d);
  fs::create_directories(d / "ubus");
  return d;
}

// Starts argv[0] with its stdout (and, if given, stderr) to those files; returns its pid.
pid_t spawn(std::vector<std::string> a, const fs::path& out, const fs::path& err = {}) {
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (!err.empty()) posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

// Starts greenwave with args; returns its pid. stdout/stderr go to dir/stdout, dir/stderr.
pid_t start(const fs::path& dir, const std::vector<std::string>& extra) {
  std::vector<std::string> a{GW_GREENWAVE, "run", "--scenario", GW_SHORT_SCENARIO, "--out", (dir / "out").string(),
                             "--no-plots"};
  a.insert(a.end(), extra.begin(), extra.end());
  // The ECU executable only where the host starts ECU processes (greenwave refuses the
  // option for inproc and attached runs).
  const bool spawns = std::find(extra.begin(), extra.end(), "inproc") == extra.end() &&
                      std::find(extra.begin(), extra.end(), "--attach") == extra.end();
  if (spawns) a.insert(a.end(), {"--ecu-binary", GW_ECU_BINARY});
  ::setenv("GREENWAVE_UBUS_DIR", (dir / "ubus").c_str(), 1);
  return spawn(std::move(a), dir / "stdout", dir / "stderr");
}

// RunOut::dir is where the run's results are: --out when it finished, out.incomplete when it
// failed or was interrupted (greenwave leaves --out as it was then).
RunOut finish(pid_t pid, const fs::path& dir) {
  int st = 0;
  ::waitpid(pid, &st, 0);
  const int code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return {code, slurp(dir / "stdout"), slurp(dir / "stderr"), code == 1 ? dir / "out.incomplete" : dir / "out"};
}

RunOut run(const std::string& name, const std::vector<std::string>& extra) {
  const auto dir = fresh_dir(name);
  return finish(start(dir, extra), dir);
}

// The per-vehicle table and platoon line of the printed summary, without the transport name.
std::string table_of(const std::string& out) {
  const auto b = out.rfind("\nscenario ", out.find("platoon:")) + 1;  // the table's first line
  const auto e = out.find("\n", out.find("platoon:"));
  std::string t = out.substr(b, e - b);
  return std::regex_replace(t, std::regex("\\(transport: [a-z]+\\)"), "");
}

// With --deterministic the ECUs put 0 in the frame fields that carry host-clock measurements
// (execution time is measured on CLOCK_MONOTONIC_RAW whatever the clock mode):
// EcuTickDone ControlExecTime + Overrun, EcuStatus TaskLoad + DeadlineMisses. Then two
// lockstep runs must give byte-identical logs, their bus-time timestamps included.
// First differing line of two logs ("" if equal); gtest's own string diff of multi-MB logs
// would need gigabytes.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream ia(a), ib(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ha = static_cast<bool>(std::getline(ia, la)), hb = static_cast<bool>(std::getline(ib, lb));
    if (!ha && !hb) return "";
    if (!ha || !hb || la != lb) return fmt::format("line {}: '{}' vs '{}'", line, ha ? la : "<end>", hb ? lb : "<end>");
  }
}

// A candump log without its timestamp field "(sec.usec) ".
// (std::regex recurses per character: on a multi-megabyte log it overflows the stack.)
std::string strip_timestamps(const std::string& log) {
  std::string out;
  out.reserve(log.size());
  std::size_t pos = 0;
  while (pos < log.size()) {
    std::size_t eol = log.find('\n', pos);
    if (eol == std::string::npos) eol = log.size();
    std::size_t start = pos;
    if (log[pos] == '(') {
      const std::size_t close = log.find(") ", pos);
      if (close != std::string::npos && close < eol) start = close + 2;
    }
    out.append(log, start, eol - start);
    out.push_back('\n');
    pos = eol + 1;
  }
  return out;
}

// Removes a run's folder once the test has passed (kept for inspection when it failed).
void cleanup(const RunOut& r) {
  if (!::testing::Test::HasFailure()) fs::remove_all(r.dir.parent_path());
}

nlohmann::json summary(const fs::path& out) { return nlohmann::json::parse(slurp(out / "summary.json")); }
nlohmann::json report(const fs::path& out) { return nlohmann::json::parse(slurp(out / "bus_report.json")); }

constexpr int kVehicles = 5;  // tests/bus_run/short.toml

TEST(BusRun, LockstepUbusProcessesGiveExactlyTheInprocResultsAndTraces) {
  const RunOut in = run("eq_inproc", {"--bus", "inproc", "--deterministic"});
  const RunOut ub = run("eq_ubus", {"--bus", "ubus", "--deterministic"});
  ASSERT_EQ(in.code, 0) << in.err;
  ASSERT_EQ(ub.code, 0) << ub.err;
  // The printed table, to the last digit.
  EXPECT_EQ(table_of(in.out), table_of(ub.out));
  // summary.json: every per-vehicle number identical; only "transport" differs.
  auto a = summary(in.dir), b = summary(ub.dir);
  EXPECT_EQ(a["transport"], "inproc");
  EXPECT_EQ(b["transport"], "ubus");
  ASSERT_EQ(a["vehicles"].size(), static_cast<std::size_t>(kVehicles));
  EXPECT_EQ(a["vehicles"], b["vehicles"]);
  EXPECT_EQ(a["simulated_s"], b["simulated_s"]);
  // The leader structure the scenario is built for: 1 initial, 4 (heavy) by condition 2.
  EXPECT_EQ(a["vehicles"][0]["role"], "leader");
  EXPECT_EQ(a["vehicles"][3]["role"], "leader");
  EXPECT_EQ(a["vehicles"][3]["reason"], "condition2");
  EXPECT_EQ(a["vehicles"][1]["role"], "follower");
  // Each decision carries the ECU's own numbers (as the in-process run states them) and the
  // host's EcuStatus reading beside them, whichever the transport.
  for (const auto* j : {&a, &b}) {
    const std::string follower = (*j)["vehicles"][1]["decision"];
    EXPECT_NE(follower.find("Avg(eta_tr)"), std::string::npos) << follower;
    EXPECT_NE(follower.find("| EcuStatus at release: Mode Acc"), std::string::npos) << follower;
    const std::string heavy = (*j)["vehicles"][3]["decision"];
    EXPECT_NE(heavy.find("NEW LEADER (condition 2)"), std::string::npos) << heavy;
  }
  // Both report each ECU's task statistics; lockstep arms no deadlines.
  for (const auto* rep : {&in.dir, &ub.dir}) {
    const auto j = report(*rep);
    ASSERT_EQ(j["ecus"].size(), static_cast<std::size_t>(kVehicles));
    for (const auto& e : j["ecus"]) {
      const auto& c = e["timing"]["tasks"]["control"];
      EXPECT_GT(c["count"].get<int>(), 1000) << e;
      EXPECT_EQ(c["deadline_misses"]["total"].get<int>(), 0) << e;
      EXPECT_EQ(e["timing"]["counters"]["run_ticks"], c["count"]) << e;
    }
  }
  // Same frames on every channel, apart from the timestamps: the bus adds nothing.
  for (int k = 1; k <= kVehicles; ++k) {
    const auto name = fmt::format("can/gw{:02}.log", k);
    const std::string la = strip_timestamps(slurp(in.dir / name));
    const std::string lb = strip_timestamps(slurp(ub.dir / name));
    EXPECT_GT(la.size(), 1000U) << name;
    EXPECT_EQ(first_difference(la, lb), "") << name;
  }
  cleanup(in);
  cleanup(ub);
}

TEST(BusRun, SameUbusRunTwiceGivesByteIdenticalTraces) {
  const std::vector<std::string> args{"--bus", "ubus", "--v2v-loss", "0.2", "--v2v-jitter-ms", "30", "--seed", "7",
                                      "--deterministic"};
  const RunOut r1 = run("twice1", args);
  const RunOut r2 = run("twice2", args);
  ASSERT_EQ(r1.code, 0) << r1.err;
  ASSERT_EQ(r2.code, 0) << r2.err;
  for (int k = 1; k <= kVehicles; ++k) {
    const auto name = fmt::format("can/gw{:02}.log", k);
    const std::string a = slurp(r1.dir / name), b = slurp(r2.dir / name);
    // Lockstep traces carry bus time (docs/trace_inspection.md): timestamps included.
    EXPECT_EQ(first_difference(a, b), "") << name;
  }
  // Loss is seeded: both runs lost the same beacons, and some were lost (20 %).
  EXPECT_EQ(report(r1.dir)["v2v"]["lost"], report(r2.dir)["v2v"]["lost"]);
  EXPECT_GT(report(r1.dir)["v2v"]["lost"].get<int>(), 0);
  cleanup(r1);
  cleanup(r2);
}

// Starts a ubus run and waits until its run phase shows on the progress line; returns the
// host's pid and sets `ecu` to the pid of its greenwave-ecu process for `node`.
pid_t start_and_wait_for_run_phase(const fs::path& dir, const std::vector<std::string>& extra, int node, pid_t& ecu) {
  const pid_t host = start(dir, extra);
  bool running = false;
  for (int i = 0; i < 6000 && !running; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    running = slurp(dir / "stderr").find("t = ") != std::string::npos;  // the progress line
  }
  EXPECT_TRUE(running) << slurp(dir / "stderr");
  ecu = -1;
  const std::string node_arg = fmt::format("--node {} ", node);
  for (const auto& e : fs::directory_iterator("/proc")) {
    std::string args = slurp(e.path() / "cmdline");
    std::replace(args.begin(), args.end(), '\0', ' ');
    if (args.find(node_arg) != std::string::npos && args.find(GW_ECU_BINARY) != std::string::npos) {
      const std::string stat = slurp(e.path() / "stat");
      const auto rp = stat.rfind(')');
      int ppid = 0;
      std::sscanf(stat.c_str() + rp + 2, "%*c %d", &ppid);
      if (ppid == host) ecu = std::stoi(e.path().filename().string());
    }
  }
  return host;
}

TEST(BusRun, KilledEcuIsNamedAndTheDataSoFarIsOnDisk) {
  const auto dir = fresh_dir("kill");
  pid_t victim = -1;
  const pid_t host = start_and_wait_for_run_phase(dir, {"--bus", "ubus", "--progress", "1"}, 3, victim);
  ASSERT_GT(victim, 0);
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  const RunOut r = finish(host, dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("ECU node(s) 3 stopped"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("killed by signal 9"), std::string::npos) << r.err;
  // Results so far: summary.json with a partial run, the report naming node 3, every trace.
  const auto j = summary(r.dir);
  EXPECT_GT(j["simulated_s"].get<double>(), 0.0);
  EXPECT_EQ(j["vehicles"].size(), static_cast<std::size_t>(kVehicles));
  const auto rep = report(r.dir);
  EXPECT_EQ(rep["ok"], false);
  ASSERT_EQ(rep["failed_nodes"].size(), 1U);
  EXPECT_EQ(rep["failed_nodes"][0]["node"], 3);
  for (int k = 1; k <= kVehicles; ++k)
    EXPECT_GT(fs::file_size(r.dir / fmt::format("can/gw{:02}.log", k)), 1000U) << k;
  cleanup(r);
}

// A silent ECU (alive, but answering nothing: SIGSTOP) is named as late by the lockstep
// master after the tick timeout, and everything recorded so far is on disk.
TEST(BusRun, SilentEcuIsNamedAsLateAndTheDataSoFarIsOnDisk) {
  const auto dir = fresh_dir("silent");
  pid_t victim = -1;
  const pid_t host =
      start_and_wait_for_run_phase(dir, {"--bus", "ubus", "--progress", "1", "--tick-timeout-s", "1"}, 2, victim);
  ASSERT_GT(victim, 0);
  ASSERT_EQ(::kill(victim, SIGSTOP), 0);
  const RunOut r = finish(host, dir);
  ::kill(victim, SIGKILL);  // the host ends its ECUs; this one may still be stopped
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("ECU node(s) 2 late: no EcuTickDone for tick"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("within 1.0 s"), std::string::npos) << r.err;
  const auto rep = report(r.dir);
  EXPECT_EQ(rep["ok"], false);
  ASSERT_EQ(rep["failed_nodes"].size(), 1U);
  EXPECT_EQ(rep["failed_nodes"][0]["node"], 2);
  EXPECT_GT(summary(r.dir)["simulated_s"].get<double>(), 0.0);
  for (int k = 1; k <= kVehicles; ++k)
    EXPECT_GT(fs::file_size(r.dir / fmt::format("can/gw{:02}.log", k)), 1000U) << k;
  cleanup(r);
}

TEST(BusRun, V2vOutageDegradesTheFollowerToAccAndItRecoversWithoutCollision) {
  // Every beacon sent in [20 s, 25 s) is lost. beacon_timeout_s = 1 s: node 2 must be in ACC
  // from about 21 s until the first beacon after 25 s, and back in CACC afterwards.
  const RunOut r = run("outage", {"--bus", "inproc", "--v2v-outage", "20:25"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rep = report(r.dir);
  EXPECT_GT(rep["v2v"]["lost"].get<int>(), 4 * 50 - 10);  // 4 links x 50 beacons (10 Hz x 5 s)
  const auto& modes = rep["ecus"][1]["modes"];
  double acc_at = -1.0, cacc_after = -1.0;
  for (const auto& m : modes) {
    const double t = m["t_s"].get<double>();
    if (m["mode"] == "Acc" && t >= 20.0 && t < 26.0 && acc_at < 0) acc_at = t;
    if (m["mode"] == "Cacc" && acc_at > 0 && t > acc_at && cacc_after < 0) cacc_after = t;
  }
  EXPECT_GE(acc_at, 20.0) << modes.dump();
  EXPECT_GE(cacc_after, 25.0) << modes.dump();
  EXPECT_LT(cacc_after, 27.0) << modes.dump();
  const auto sum = summary(r.dir);
  for (const auto& v : sum["vehicles"]) EXPECT_EQ(v["collisions"], 0);
  cleanup(r);
}

// Last "t = <s> s" of the progress line in `text`, −1 when none yet.
double last_progress_s(const std::string& text) {
  const auto p = text.rfind("t = ");
  return p == std::string::npos ? -1.0 : std::atof(text.c_str() + p + 4);
}

// "host sync late <n>" of an ECU's stats line, −1 when missing.
int sync_late_of(const std::string& ecu_out) {
  std::smatch m;
  if (!std::regex_search(ecu_out, m, std::regex("host sync late ([0-9]+)"))) return -1;
  return std::stoi(m[1].str());
}

TEST(BusRun, RealtimeDelayedSyncIsReportedAsDeadlineMissByEveryEcu) {
  // Real time: the host holds Run tick 200 (t = 2 s) back by 60 ms = 6 ECU periods. Each ECU
  // releases itself every 10 ms and finds no new tick for ≈ 6 releases in a row: the 2nd such
  // release (kLateSyncReleases) counts one host-sync overrun = one control deadline miss, in
  // its stats line and in EcuStatus.DeadlineMisses (bus_report.json). The run is stopped by
  // SIGINT once t ≥ 3.5 s (the short scenario lasts ≈ 170 s in real time).
  const auto dir = fresh_dir("delay_sync");
  const pid_t host = start(dir, {"--bus", "ubus", "--clock", "realtime", "--progress", "1", "--delay-sync", "200:60"});
  bool past = false;
  for (int i = 0; i < 4500 && !past; ++i) {  // ≤ 45 s: planning (a few s) + 3.5 s of run
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    past = last_progress_s(slurp(dir / "stderr")) >= 3.5;
  }
  ASSERT_TRUE(past) << slurp(dir / "stdout") << slurp(dir / "stderr");
  ASSERT_EQ(::kill(host, SIGINT), 0);
  const RunOut r = finish(host, dir);
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  const auto rep = report(r.dir);
  EXPECT_EQ(rep["clock"], "realtime");
  // The host knows it held the tick back: the 60 ms sleep starts just after release k, so
  // release k+1 (due 10 ms after k) is 60 − 10 = 50 ms late (1 ms slack for the sleep start).
  EXPECT_GE(rep["release"]["max_late_us"].get<double>(), 49'000.0);
  EXPECT_GE(rep["release"]["host_overruns"].get<int>(), 1);
  ASSERT_EQ(rep["ecus"].size(), static_cast<std::size_t>(kVehicles));
  for (int k = 1; k <= kVehicles; ++k) {
    const auto& e = rep["ecus"][static_cast<std::size_t>(k - 1)];
    EXPECT_GE(e["deadline_misses"].get<int>(), 1) << "node " << k;
    const std::string out = slurp(r.dir / fmt::format("ecu/gw{:02}.out", k));
    // The delayed tick is one episode; host stalls > 10 ms on a loaded machine can add more
    // (the exact count is proven on a fake clock in tests/ecu_node/ecu_node_realtime_test.cpp).
    EXPECT_GE(sync_late_of(out), 1) << out;
    // bus_report.json carries the ECU's own statistics (its --stats-json), misses by cause.
    const auto& c = e["timing"]["tasks"]["control"];
    EXPECT_EQ(c["deadline_misses"]["input_late"].get<int>(), sync_late_of(out)) << c;
    EXPECT_EQ(c["deadline_misses"]["total"].get<int>(),
              c["deadline_misses"]["late_start"].get<int>() + c["deadline_misses"]["long_execution"].get<int>() +
                  c["deadline_misses"]["input_late"].get<int>())
        << c;
    EXPECT_GT(c["jitter_us"]["max"].get<double>(), 0.0) << c;
  }
  cleanup(r);
}

// HIL: the ECUs are started by someone else (here: this test, before the host), the host
// attaches to their channels; the outcome is that of the run that spawns them itself.
TEST(BusRun, AttachedEcusStartedBySomeoneElseGiveTheSpawnedRunsResults) {
  const RunOut ref = run("attach_ref", {"--bus", "ubus", "--deterministic"});
  ASSERT_EQ(ref.code, 0) << ref.err;
  const auto dir = fresh_dir("attach");
  ::setenv("GREENWAVE_UBUS_DIR", (dir / "ubus").c_str(), 1);
  std::vector<pid_t> ecus;
  for (int k = 1; k <= kVehicles; ++k) {
    const pid_t pid = spawn({GW_ECU_BINARY, "--scenario", GW_SHORT_SCENARIO, "--node", std::to_string(k), "--bus",
                             fmt::format("ubus:gw{:02}", k), "--clock", "lockstep", "--deterministic"},
                            dir / fmt::format("ecu{}.out", k));
    ASSERT_GT(pid, 0);
    ecus.push_back(pid);
  }
  const RunOut at = finish(start(dir, {"--bus", "ubus", "--attach", "--deterministic"}), dir);
  ASSERT_EQ(at.code, 0) << at.err;
  EXPECT_NE(at.out.find("attach: waiting"), std::string::npos) << at.out;
  // The host's Stop ended every attached ECU normally.
  for (std::size_t i = 0; i < ecus.size(); ++i) {
    int st = 0;
    ASSERT_EQ(::waitpid(ecus[i], &st, 0), ecus[i]);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "ECU " << i + 1;
  }
  // Every number the same; the decision text of an attached ECU is the host's EcuStatus
  // reading only (the host cannot read another's ECU log), so it is compared to that part.
  auto va = summary(ref.dir)["vehicles"], vb = summary(at.dir)["vehicles"];
  ASSERT_EQ(va.size(), vb.size());
  for (std::size_t i = 0; i < va.size(); ++i) {
    const std::string da = va[i]["decision"], db = vb[i]["decision"];
    EXPECT_NE(da.find(" | EcuStatus at release"), std::string::npos) << da;
    EXPECT_EQ(db.substr(db.find("EcuStatus at release")), da.substr(da.find("EcuStatus at release"))) << db;
    va[i].erase("decision");
    vb[i].erase("decision");
  }
  EXPECT_EQ(va, vb);
  EXPECT_EQ(table_of(ref.out), table_of(at.out));
  for (int k = 1; k <= kVehicles; ++k) {
    const auto name = fmt::format("can/gw{:02}.log", k);
    EXPECT_EQ(first_difference(strip_timestamps(slurp(ref.dir / name)), strip_timestamps(slurp(at.dir / name))), "")
        << name;
  }
  cleanup(ref);
  cleanup(at);
}

TEST(BusRun, AttachWithoutTheEcusNamesTheFirstMissingNode) {
  const RunOut r = run("attach_none", {"--bus", "ubus", "--attach", "--attach-timeout-s", "0.5"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("ECU node 1 did not join channel ubus:gw01 within"), std::string::npos) << r.err;
  cleanup(r);
}

TEST(BusRun, SocketcanWithoutAfCanFailsWithAClearMessage) {
  const RunOut r = run("socketcan", {"--bus", "socketcan:vcan"});
  if (r.code == 0) GTEST_SKIP() << "this kernel has AF_CAN";
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("SocketCAN is not available on this kernel"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("AF_CAN"), std::string::npos) << r.err;
  cleanup(r);
}

}  // namespace
