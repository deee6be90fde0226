// The plan hops over CAN FD ([bus] plan_transfer = "fd", docs/canfd.md) end to end: the
// lockstep results equal the classic-CAN run's (the same tables travel, only in other
// frames), on inproc and on ubus with one ECU process per vehicle; the traces carry CAN FD
// frames (candump "##") of TX_DL 64 on the plan IDs and nothing else changes format; the
// option is refused where it does not apply.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct RunOut {
  int code = -1;
  std::string out, err;
  fs::path dir;
};

fs::path work_dir() {
  const fs::path d = fs::temp_directory_path() / fmt::format("gw_canfd_{}", ::getpid());
  fs::create_directories(d);
  return d;
}

// short.toml with an extra [bus] section.
fs::path scenario_with_bus(const std::string& name, const std::string& bus_section) {
  const fs::path p = work_dir() / (name + ".toml");
  std::ofstream(p) << slurp(GW_SHORT_SCENARIO) << "\n[bus]\n" << bus_section << "\n";
  return p;
}

// `greenwave <command> --scenario S` with `extra`; `out_option`: how the command names its
// output ("--out DIR" for run and baseline, the CSV file for plan).
RunOut run_command(const std::string& command, const std::string& name, const fs::path& scenario,
                   const std::vector<std::string>& extra, const std::string& out_option) {
  const fs::path dir = work_dir() / name;
  fs::remove_all(dir);
  fs::create_directories(dir / "ubus");
  std::string cmd = fmt::format("GREENWAVE_UBUS_DIR='{}' '{}' {} --scenario '{}' {}", (dir / "ubus").string(), GW_GREENWAVE,
                                command, scenario.string(), out_option.empty() ? "--out '" + (dir / "out").string() + "'" : out_option);
  for (const auto& a : extra) cmd += " " + a;
  cmd += fmt::format(" > '{}' 2> '{}'", (dir / "stdout").string(), (dir / "stderr").string());
  const int st = std::system(cmd.c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(dir / "stdout"), slurp(dir / "stderr"), dir / "out"};
}

RunOut run(const std::string& name, const fs::path& scenario, const std::vector<std::string>& extra) {
  std::vector<std::string> args{"--no-plots"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_command("run", name, scenario, args, "");
}

nlohmann::json json_of(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

struct FrameCount {
  int fd_plan = 0, classic_plan = 0, fd_other = 0, fd_len64 = 0;
};

// Frames of one candump log: the plan IDs 0x600..0x603 in either format, CAN FD elsewhere.
FrameCount count_frames(const std::string& log) {
  FrameCount c;
  std::istringstream in(log);
  std::string line;
  const std::regex frame(R"(^\(\d+\.\d+\) \S+ ([0-9A-F]{3})(##?)([0-9A-F]?)([0-9A-F]*)$)");
  std::smatch m;
  while (std::getline(in, line)) {
    if (!std::regex_match(line, m, frame)) continue;
    const unsigned id = static_cast<unsigned>(std::stoul(m[1].str(), nullptr, 16));
    const bool fd = m[2].str() == "##";
    const bool plan = id >= 0x600 && id <= 0x603;
    if (fd && plan) {
      ++c.fd_plan;
      EXPECT_EQ(std::stoi(m[3].str(), nullptr, 16) & 0x1, 1) << line;  // BRS set (the digit also has CANFD_FDF 0x4)
      if (m[4].str().size() == 128) ++c.fd_len64;
    } else if (plan) {
      ++c.classic_plan;
    } else if (fd) {
      ++c.fd_other;
    }
  }
  return c;
}

constexpr int kVehicles = 5;

TEST(CanFdBus, LockstepFdPlanHopsGiveTheClassicResultsOnInprocAndUbus) {
  const fs::path classic = scenario_with_bus("classic", "plan_transfer = \"classic\"");
  const fs::path fd = scenario_with_bus("fd", "plan_transfer = \"fd\"");
  const RunOut c = run("classic_inproc", classic, {"--bus", "inproc", "--deterministic"});
  const RunOut fi = run("fd_inproc", fd, {"--bus", "inproc", "--deterministic"});
  const RunOut fu = run("fd_ubus", fd, {"--bus", "ubus", "--deterministic", "--ecu-binary", GW_ECU_BINARY});
  ASSERT_EQ(c.code, 0) << c.err;
  ASSERT_EQ(fi.code, 0) << fi.err;
  ASSERT_EQ(fu.code, 0) << fu.err;
  const auto sc = json_of(c.dir / "summary.json"), si = json_of(fi.dir / "summary.json"), su = json_of(fu.dir / "summary.json");
  ASSERT_EQ(sc["vehicles"].size(), static_cast<std::size_t>(kVehicles));
  EXPECT_EQ(sc["vehicles"], si["vehicles"]);  // simulated time stands still while planning
  EXPECT_EQ(si["vehicles"], su["vehicles"]);
  // Planning is shorter: a 64-byte frame carries 63 plan bytes, a classic one 7.
  const int hold_classic = json_of(c.dir / "bus_report.json")["hold_ticks"];
  const int hold_fd = json_of(fi.dir / "bus_report.json")["hold_ticks"];
  std::printf("hold ticks: classic %d, CAN FD %d\n", hold_classic, hold_fd);
  EXPECT_LT(hold_fd, hold_classic);
  EXPECT_EQ(json_of(fu.dir / "bus_report.json")["hold_ticks"], hold_fd);
  for (int k = 1; k <= kVehicles; ++k) {
    const auto name = fmt::format("can/gw{:02}.log", k);
    const FrameCount a = count_frames(slurp(c.dir / name));
    const FrameCount b = count_frames(slurp(fi.dir / name));
    const FrameCount u = count_frames(slurp(fu.dir / name));
    EXPECT_EQ(a.fd_plan + a.fd_other, 0) << name;
    EXPECT_GT(a.classic_plan, 0) << name;
    EXPECT_EQ(b.classic_plan, 0) << name;  // every plan frame, FC included, is CAN FD
    EXPECT_EQ(b.fd_other, 0) << name;      // and nothing else
    EXPECT_GT(b.fd_len64, 0) << name;
    EXPECT_LT(b.fd_plan * 5, a.classic_plan) << name;
    EXPECT_EQ(u.fd_plan, b.fd_plan) << name;
    EXPECT_EQ(u.fd_len64, b.fd_len64) << name;
  }
  for (const RunOut* r : {&c, &fi, &fu})
    if (!::testing::Test::HasFailure()) fs::remove_all(r->dir.parent_path());
}

TEST(CanFdBus, PlanTransferIsRefusedWhereItDoesNotApplyAndBadValuesAreNamed) {
  const fs::path fd = scenario_with_bus("fd_direct", "plan_transfer = \"fd\"");
  const RunOut d = run("direct", fd, {"--bus", "direct"});
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.err.find("[bus] plan_transfer chooses the frames of the plan hops on a bus; it does not apply to --bus direct"),
            std::string::npos)
      << d.err;
  const fs::path bad = scenario_with_bus("bad", "plan_transfer = \"flexray\"");
  const RunOut b = run("bad", bad, {"--bus", "inproc"});
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("bus.plan_transfer"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("unknown plan transfer 'flexray' (expected \"classic\" or \"fd\")"), std::string::npos) << b.err;
  const fs::path extra = scenario_with_bus("extra", "plan_transfer = \"fd\"\ntx_dl = 64");
  const RunOut e = run("extra", extra, {"--bus", "inproc"});
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("tx_dl"), std::string::npos) << e.err;
}

// Every command that reads a scenario but runs no bus refuses a [bus] section, whatever its
// value, and says which option and why; the same scenario without it is taken.
TEST(CanFdBus, CommandsWithoutABusRefuseTheBusSection) {
  const std::string why = "[bus] plan_transfer chooses the frames of the plan hops on a bus; it does not apply to ";
  for (const char* value : {"fd", "classic"}) {
    const fs::path sc = scenario_with_bus(fmt::format("nobus_{}", value), fmt::format("plan_transfer = \"{}\"", value));
    const std::string csv = "--out '" + (work_dir() / "plan.csv").string() + "'";
    const RunOut p = run_command("plan", fmt::format("plan_{}", value), sc, {"--vehicle", "1"}, csv);
    EXPECT_EQ(p.code, 2) << value;
    EXPECT_NE(p.err.find(why + "greenwave plan (one vehicle's DP plan, computed here without a bus)"), std::string::npos)
        << p.err;
    EXPECT_FALSE(fs::exists(work_dir() / "plan.csv"));
    const RunOut b = run_command("baseline", fmt::format("baseline_{}", value), sc, {"--no-plots"}, "");
    EXPECT_EQ(b.code, 2) << value;
    EXPECT_NE(b.err.find(why + "greenwave baseline (SUMO's drivers, no ECUs, no bus)"), std::string::npos) << b.err;
    EXPECT_FALSE(fs::exists(b.dir / "summary.json"));
    const RunOut c = run(fmt::format("controller_baseline_{}", value), sc, {"--controller", "baseline"});
    EXPECT_EQ(c.code, 2) << value;
    EXPECT_NE(c.err.find(why + "--controller baseline"), std::string::npos) << c.err;
  }
  const std::string csv = "--out '" + (work_dir() / "plan_ok.csv").string() + "'";
  const RunOut ok = run_command("plan", "plan_without_bus", GW_SHORT_SCENARIO, {"--vehicle", "1"}, csv);
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(work_dir() / "plan_ok.csv"));
}

}  // namespace
