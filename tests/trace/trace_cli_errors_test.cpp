// greenwave-trace's bad input (docs/errors.md: exit 2, a message naming the option, its value
// and the rule), and filters whose names the DBC lacks: refused with the closest DBC name.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "tests/support/run_shell.hpp"

namespace {

using gw::test::run_shell;

class TraceCliErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    log_ = ::testing::TempDir() + "gw_cli_err_" + std::to_string(getpid()) + ".log";
    std::ofstream out(log_);
    out << "(0.000000) gw01 100#0102030405060708\n(0.010000) gw01 100#0102030405060708\n";
  }
  // Runs greenwave-trace ARGS; expects exit 2 and `message` in the output. Under a timeout:
  // a record or monitor that takes a bad value as "forever" must fail the test, not hang it.
  void expect_bad(const std::string& args, const std::string& message) {
    int status = 0;
    const std::string out = run_shell("timeout 30 " + std::string(GW_TRACE_CLI) + " " + args + " 2>&1", status);
    EXPECT_EQ(status, 2) << args << "\n" << out;
    EXPECT_NE(out.find(message), std::string::npos) << args << "\n" << out;
    EXPECT_EQ(out.find("179769"), std::string::npos) << args << ": CLI11's range text\n" << out;
  }
  std::string log_;
};

TEST_F(TraceCliErrors, OptionValuesAndSubcommandsExitTwo) {
  expect_bad("stats --bitrate -5 " + log_, "--bitrate: '-5' is not a finite number > 0");
  expect_bad("stats --bitrate abc " + log_, "--bitrate: 'abc' is not a finite number > 0");
  expect_bad("stats --data-bitrate 0 " + log_, "--data-bitrate: '0' is not a finite number > 0");
  expect_bad("stats --late-tolerance 2 " + log_, "--late-tolerance: '2' is not a finite number in [0, 0.5]");
  expect_bad("stats --early-fraction nan " + log_, "--early-fraction: 'nan' is not a finite number in [0, 1]");
  expect_bad("stats --from -1 " + log_, "--from: '-1' is not a finite number >= 0");
  expect_bad("stast " + log_, "'stast' is not a command (stats, filter, export, import, decode, e2e, isotp, plot, monitor, "
                              "record, replay); closest: stats");
  expect_bad("", "A subcommand is required");
  expect_bad("stats", "log is required");
  expect_bad("stats --turbo " + log_, "The following argument was not expected: --turbo");
  expect_bad("import --base -1 x.asc", "--base: '-1' is not a finite number >= 0");
  expect_bad("monitor --bus ubus:x --refresh-ms 5", "--refresh-ms: '5' is not an integer in [20, 10000]");
  expect_bad("monitor --bus ubus:x --seconds -1", "--seconds: '-1' is not a finite number >= 0");
  expect_bad("record --bus ubus:x --count -1 x.log", "--count: '-1' is not a non-negative integer");
  expect_bad("record --bus ubus:x --seconds -1 x.log", "--seconds: '-1' is not a finite number >= 0");
  expect_bad("export --channels gw01 " + log_, "--channels requires --asc");
  expect_bad("export --asc - --channels gw01,gw01 " + log_, "--channels names gw01 twice");
  expect_bad("replay --bus ubus:x /nonexistent.log", "/nonexistent.log: cannot open");
  int status = 0;
  run_shell(std::string(GW_TRACE_CLI) + " --help > /dev/null", status);
  EXPECT_EQ(status, 0);
}

TEST_F(TraceCliErrors, AWindowEndingBeforeItStartsIsRefused) {
  expect_bad("stats --from 10 --to 5 " + log_, "greenwave-trace stats: --to 5 is before --from 10: the window holds no time");
  expect_bad("decode --from 10 --to 5 " + log_, "greenwave-trace decode: --to 5 is before --from 10");
  expect_bad("plot --signal Speed --from 10 --to 5 -o x.png " + log_, "greenwave-trace plot: --to 5 is before --from 10");
}

TEST_F(TraceCliErrors, NamesTheDbcLacksAreRefusedWithTheClosest) {
  expect_bad("decode --node ECUU " + log_, "--node 'ECUU': not a DBC node (the transmitters are HOST and ECU); closest: ECU");
  expect_bad("decode --message 'VehicleStat' " + log_, "--message 'VehicleStat': matches no message of the DBC; closest: VehicleState");
  expect_bad("decode --message 'NoSuch*' " + log_, "--message 'NoSuch*': matches no message of the DBC; closest: ");
  expect_bad("decode --signal Sped " + log_, "--signal 'Sped': matches no signal of the DBC; closest: Speed");
  expect_bad("decode --signal Nope " + log_, "--signal 'Nope': matches no signal of the DBC; closest: ");
  // Valid names that exclude each other.
  expect_bad("decode --message 'Spat*' --node ECU " + log_, "--message 'Spat*' --node ECU: no DBC message passes these filters together");
  expect_bad("decode --message VehicleState --signal Phase " + log_,
             "--signal 'Phase': matches no signal of the messages --message 'VehicleState' keeps; it matches SpatLight0.Phase");
  expect_bad("plot --signal Sped -o x.png " + log_, "--signal 'Sped': matches no signal of the DBC; closest: Speed");
}

// A valid glob that keeps nothing of this trace: rc 0, and the output says why it is empty.
TEST_F(TraceCliErrors, AValidFilterThatKeepsNothingSaysSo) {
  int status = 0;
  const std::string ch = run_shell(std::string(GW_TRACE_CLI) + " decode --channel 'gw9*' " + log_ + " 2>&1", status);
  EXPECT_EQ(status, 0) << ch;
  EXPECT_NE(ch.find("no frame passed the filters: --channel 'gw9*' matches none of the trace's channels (gw01)"), std::string::npos)
      << ch;
  const std::string msg = run_shell(std::string(GW_TRACE_CLI) + " decode --message SpatLight0 " + log_ + " 2>&1", status);
  EXPECT_EQ(status, 0) << msg;
  EXPECT_NE(msg.find("no frame passed the filters: 2 frame(s) read"), std::string::npos) << msg;
}

// An output the plot cannot write: one line naming the path and the system's reason, before
// any decoding, exit 2; no Python traceback.
TEST_F(TraceCliErrors, PlotChecksItsOutputFirst) {
  int status = 0;
  const std::string out = run_shell(std::string(GW_TRACE_CLI) + " plot --signal Speed -o /proc/x.png " + log_ + " 2>&1", status);
  EXPECT_EQ(status, 2) << out;
  EXPECT_EQ(out, "greenwave-trace plot: -o /proc/x.png: cannot write: No such file or directory\n");
  const std::string folder = ::testing::TempDir() + "gw_cli_plot_dir.png";
  mkdir(folder.c_str(), 0755);
  const std::string d = run_shell(std::string(GW_TRACE_CLI) + " plot --signal Speed -o " + folder + " " + log_ + " 2>&1", status);
  EXPECT_EQ(status, 2) << d;
  EXPECT_EQ(d, "greenwave-trace plot: -o " + folder + ": is a directory\n");
  // Nothing to draw: exit 1, one line, and no empty PNG left behind.
  const std::string png = ::testing::TempDir() + "gw_cli_nothing_" + std::to_string(getpid()) + ".png";
  const std::string none = run_shell(std::string(GW_TRACE_CLI) + " plot --signal Phase -o " + png + " " + log_ + " 2>&1", status);
  EXPECT_EQ(status, 1) << none;
  EXPECT_EQ(none.find("Traceback"), std::string::npos) << none;
  EXPECT_NE(access(png.c_str(), F_OK), 0) << png;
}

}  // namespace
