// Throughput of `greenwave run` in lockstep (docs/throughput.md), in one invocation:
//   1. paper-II (or --scenario) on ubus (one greenwave-ecu process per vehicle) and inproc
//      (the EcuNodes in the host process), traces on (the default) and --no-traces, for this
//      build and, with --old-dir, a baseline build's greenwave + greenwave-ecu side by side;
//   2. whether the two builds give the same results: summary.json byte for byte and every
//      host candump log line apart from its timestamp, on --deterministic runs (ECUs put 0
//      in their host-clock measurement fields, so two runs may be compared at all);
//   3. a scaling table: real-time factor and CPU per tick against the number of vehicles
//      (--scale 5,10,20,40,80) on ubus and inproc, on a scenario whose platoon is repeated
//      to that length (--scale-scenario, default tests/bus_run/short.toml);
//   4. the machine's floor for the same N: N processes woken once per tick that do nothing,
//      one wake per process or one for all (wake_floor.hpp).
// Prints figures; asserts nothing (speed is measured, never a test verdict). Every figure
// comes from one run on a shared machine: the load average is printed beside each, and CPU
// time (from wait4's rusage: the greenwave process and every ECU process it reaped,
// planning included) is the steadier measure.
//   bench_bus_run [--scenario paper-II] [--old-dir DIR] [--greenwave path] [--ecu-binary path]
//                 [--scale 5,10,20,40,80 | --scale none] [--scale-scenario path]
//                 [--no-identity | --identity-buses inproc,ubus] [--parts 1,2,3,4]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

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
#include <nlohmann/json.hpp>

#include "wake_floor.hpp"

namespace {

namespace fs = std::filesystem;

struct Build {
  std::string name, greenwave, ecu;
  bool has_no_traces = true;  // the build knows --no-traces
};

struct Figures {
  int rc = -1;
  double wall_s = 0, planning_s = 0, sim_s = 0, rtf = 0, cpu_s = 0, load = 0;
  long hold = 0, ticks = 0;
  nlohmann::json run_phase;  // this build's bus_report.json run_phase (null for older builds)
};

double load_average() {
  double l = 0;
  std::ifstream in("/proc/loadavg");
  in >> l;
  return l;
}

Figures run(const Build& b, const std::string& scenario, const std::string& bus, bool traces, bool deterministic,
            const std::string& out) {
  std::vector<std::string> args{b.greenwave, "run", "--scenario", scenario, "--out", out, "--bus", bus, "--no-plots",
                                "--progress", "0"};
  if (bus != "inproc") {
    args.push_back("--ecu-binary");
    args.push_back(b.ecu);
  }
  if (!traces) args.push_back("--no-traces");
  if (deterministic) args.push_back("--deterministic");
  Figures f;
  f.load = load_average();
  fs::create_directories(out);
  std::fflush(stdout);  // the child would write our buffered lines again
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string log = out + "/bench.stdout";
    if (std::freopen(log.c_str(), "w", stdout) == nullptr || std::freopen(log.c_str(), "a", stderr) == nullptr) _exit(127);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int st = 0;
  rusage ru{};
  if (pid > 0) wait4(pid, &st, 0, &ru);
  f.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  f.rc = pid > 0 && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  // wait4's rusage (Linux: the child's own and that of the children it reaped, i.e. every
  // ECU process): the CPU time of the whole run.
  f.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
            static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
  std::ifstream in(out + "/bus_report.json");
  if (!in) return f;
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) return f;
  f.planning_s = j.value("planning_wall_s", 0.0);
  f.sim_s = j.value("simulated_s", 0.0);
  f.rtf = j.value("real_time_factor", 0.0);
  f.hold = j.value("hold_ticks", 0L);
  f.ticks = j.value("run_ticks", 0L);
  if (j.contains("run_phase")) f.run_phase = j["run_phase"];
  return f;
}

std::string num(const nlohmann::json& j, const char* a, const char* b, const char* fmtspec) {
  if (j.is_null() || !j.contains(a) || j[a].is_null() || !j[a].contains(b)) return "-";
  return fmt::format(fmt::runtime(fmtspec), j[a][b].get<double>());
}

std::string allocs(const nlohmann::json& j) {
  if (j.is_null() || !j.contains("host_allocations") || j["host_allocations"].is_null()) return "-";
  return std::to_string(j["host_allocations"].get<long>());
}

void print_header() {
  fmt::print("{:>5} {:>7} {:>6} {:>3} {:>6} {:>7} {:>8} {:>9} {:>8} {:>9} {:>9} {:>8} {:>8} {:>7} {:>5}\n", "build", "bus",
             "traces", "rc", "ticks", "plan[s]", "run[s]", "x realtm", "cpu[s]", "host us/t", "ecus us/t", "host vcs",
             "ecu vcs", "allocs", "load");
}

void print_row(const std::string& build, const std::string& bus, const char* traces, const Figures& f) {
  const auto& rp = f.run_phase;
  const double n_ecus =
      !rp.is_null() && rp.contains("ecus") && rp["ecus"].is_object() ? rp["ecus"].value("processes", 1.0) : 1.0;
  std::string ecu_vcs = "-";
  if (!rp.is_null() && rp.contains("ecus") && rp["ecus"].is_object())
    ecu_vcs = fmt::format("{:.2f}", rp["ecus"]["voluntary_per_tick"].get<double>() / n_ecus);
  fmt::print("{:>5} {:>7} {:>6} {:>3} {:>6} {:>7.2f} {:>8.2f} {:>9.1f} {:>8.2f} {:>9} {:>9} {:>8} {:>8} {:>7} {:>5.1f}\n",
             build, bus, traces, f.rc, f.ticks, f.planning_s, f.wall_s - f.planning_s, f.rtf, f.cpu_s,
             num(rp, "host", "cpu_us_per_tick", "{:.1f}"), num(rp, "ecus", "cpu_us_per_tick", "{:.1f}"),
             num(rp, "host", "voluntary_per_tick", "{:.2f}"), ecu_vcs, allocs(rp), f.load);
  std::fflush(stdout);
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// "" when a and b hold the same summary.json and the same candump logs apart from the
// "(sec.usec)" timestamp of each line; else what differs first.
std::string compare_results(const fs::path& a, const fs::path& b) {
  if (!fs::exists(a / "summary.json") || !fs::exists(b / "summary.json")) return "a summary.json is missing";
  if (read_file(a / "summary.json") != read_file(b / "summary.json")) return "summary.json differs";
  std::size_t logs = 0, lines = 0;
  for (const auto& e : fs::directory_iterator(a / "can")) {
    if (e.path().extension() != ".log") continue;
    ++logs;
    std::ifstream fa(e.path()), fb(b / "can" / e.path().filename());
    if (!fb) return fmt::format("{} is missing in the other run", e.path().filename().string());
    std::string la, lb;
    for (long n = 1;; ++n) {
      const bool ga = static_cast<bool>(std::getline(fa, la)), gb = static_cast<bool>(std::getline(fb, lb));
      if (!ga && !gb) break;
      if (ga != gb) return fmt::format("{}: one log ends at line {}", e.path().filename().string(), n);
      const auto pa = la.find(") "), pb = lb.find(") ");
      if (la.substr(pa == std::string::npos ? 0 : pa) != lb.substr(pb == std::string::npos ? 0 : pb))
        return fmt::format("{}:{}: '{}' vs '{}'", e.path().filename().string(), n, la, lb);
      ++lines;
    }
  }
  if (logs == 0) return "no candump logs";
  return fmt::format("=identical ({} logs, {} lines)", logs, lines);
}

// The scale scenario with its platoon order repeated (cyclically) to n vehicles.
std::string scaled_scenario(const std::string& base_path, int n, const fs::path& dir) {
  const std::string text = read_file(base_path);
  const std::regex order_re(R"(order\s*=\s*\[([^\]]*)\])");
  std::smatch m;
  if (!std::regex_search(text, m, order_re)) return {};
  std::vector<std::string> classes;
  const std::string body = m[1].str();
  const std::regex item_re("\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), item_re); it != std::sregex_iterator(); ++it)
    classes.push_back((*it)[1].str());
  if (classes.empty()) return {};
  std::string order = "order = [";
  for (int i = 0; i < n; ++i) order += fmt::format("{}\"{}\"", i ? ", " : "", classes[static_cast<std::size_t>(i) % classes.size()]);
  order += "]";
  const std::string out = (dir / fmt::format("scale{}.toml", n)).string();
  std::ofstream f(out);
  f << m.prefix() << order << m.suffix();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const auto self = fs::read_symlink("/proc/self/exe").parent_path();
  std::string scenario = "paper-II";
  Build now{"new", (self.parent_path().parent_path() / "sim_host/cli/greenwave").string(),
            (self.parent_path().parent_path() / "sim_host/ecu_main/greenwave-ecu").string(), true};
  std::string old_dir, scale = "5,10,20,40,80", scale_scenario = std::string(GREENWAVE_SOURCE_DIR) + "/tests/bus_run/short.toml";
  bool identity = true;
  std::string identity_buses = "inproc,ubus";
  std::string parts = "1,2,3,4";
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--no-identity") {
      identity = false;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "bench_bus_run: %s needs a value\n", k.c_str());
      return 2;
    }
    const std::string v = argv[++i];
    if (k == "--scenario") scenario = v;
    else if (k == "--greenwave") now.greenwave = v;
    else if (k == "--ecu-binary") now.ecu = v;
    else if (k == "--old-dir") old_dir = v;
    else if (k == "--scale") scale = v;
    else if (k == "--scale-scenario") scale_scenario = v;
    else if (k == "--identity-buses") identity_buses = v;
    else if (k == "--parts") parts = v;
    else {
      std::fprintf(stderr, "bench_bus_run: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  std::vector<Build> builds{now};
  if (!old_dir.empty()) {
    Build old{"old", old_dir + "/greenwave", old_dir + "/greenwave-ecu", false};
    for (const auto& p : {old.greenwave, old.ecu})
      if (::access(p.c_str(), X_OK) != 0) {
        std::fprintf(stderr, "bench_bus_run: --old-dir %s: no executable %s\n", old_dir.c_str(), p.c_str());
        return 2;
      }
    builds.insert(builds.begin(), old);
  }
  const auto base = fs::temp_directory_path() / fmt::format("gw_bench_bus_run_{}", ::getpid());
  const std::string ubus_dir = (base / "ubus").string();
  fs::create_directories(ubus_dir);
  ::setenv("GREENWAVE_UBUS_DIR", ubus_dir.c_str(), 1);
  fmt::print("bench_bus_run: scenario {}, lockstep, {} hardware threads, load average {:.1f}\n", scenario,
             std::thread::hardware_concurrency(), load_average());
  for (const auto& b : builds) fmt::print("  {}: {}\n", b.name, b.greenwave);

  // 1. Throughput, old and new interleaved per transport so that both see the same load.
  fmt::print("\n1. {}: run phase (x realtm = simulated / run-phase wall); cpu = whole process tree incl. planning;\n"
             "   host/ecus us/t = CPU per tick in the run phase (ecus: all ECU processes together);\n"
             "   vcs = voluntary context switches per tick (ecu: per ECU process); allocs = host run-phase allocations\n",
             scenario);
  std::vector<std::pair<std::string, Figures>> rows;
  if (parts.find('1') != std::string::npos) print_header();
  for (const char* bus : {"ubus", "inproc"}) {
    if (parts.find('1') == std::string::npos) break;
    for (const auto& b : builds) {
      const Figures f = run(b, scenario, bus, true, false, (base / fmt::format("{}-{}-traces", b.name, bus)).string());
      print_row(b.name, bus, "on", f);
      rows.emplace_back(fmt::format("{} {} on", b.name, bus), f);
      if (!b.has_no_traces) continue;
      const Figures g = run(b, scenario, bus, false, false, (base / fmt::format("{}-{}-notraces", b.name, bus)).string());
      print_row(b.name, bus, "off", g);
      rows.emplace_back(fmt::format("{} {} off", b.name, bus), g);
    }
  }
  for (const char* bus : {"ubus", "inproc"}) {
    const Figures *on = nullptr, *off = nullptr, *old = nullptr;
    for (const auto& [k, f] : rows) {
      if (k == fmt::format("new {} on", bus)) on = &f;
      if (k == fmt::format("new {} off", bus)) off = &f;
      if (k == fmt::format("old {} on", bus)) old = &f;
    }
    if (on && off && on->rtf > 0 && off->rtf > 0)
      fmt::print("   {}: traces cost {:+.1f} % run-phase wall, {:+.1f} % CPU (new, on vs off)", bus,
                 100.0 * (off->rtf / on->rtf - 1.0), 100.0 * (on->cpu_s / off->cpu_s - 1.0));
    if (on && old && old->rtf > 0) fmt::print("; new/old x realtime {:.2f}, CPU {:.2f}", on->rtf / old->rtf, on->cpu_s / old->cpu_s);
    fmt::print("\n");
  }

  // 2. Same results, old and new.
  if (identity && builds.size() == 2 && parts.find('2') != std::string::npos) {
    fmt::print("\n2. old vs new, --deterministic, traces on: summary.json and candump logs apart from timestamps\n");
    for (const char* bus : {"inproc", "ubus"}) {
      if (identity_buses.find(bus) == std::string::npos) continue;
      std::vector<fs::path> dirs;
      for (const auto& b : builds) {
        dirs.push_back(base / fmt::format("{}-{}-det", b.name, bus));
        (void)run(b, scenario, bus, true, true, dirs.back().string());
      }
      const std::string d = compare_results(dirs[0], dirs[1]);
      fmt::print("   {:>7}: {}\n", bus, d.empty() ? "?" : d[0] == '=' ? d.substr(1) : "DIFFERENT: " + d);
    }
    // The default (non-deterministic) runs of part 1: the results, not the traces.
    for (const char* bus : {"inproc", "ubus"}) {
      if (parts.find('1') == std::string::npos) break;
      const auto a = read_file(base / fmt::format("old-{}-traces", bus) / "summary.json");
      const auto b = read_file(base / fmt::format("new-{}-traces", bus) / "summary.json");
      fmt::print("   {:>7}: part 1 summary.json {}\n", bus, !a.empty() && a == b ? "identical" : "DIFFERENT");
    }
  }

  // 3. Scaling.
  if (scale != "none" && parts.find('3') != std::string::npos) {
    fmt::print("\n3. scaling on {} (platoon repeated to N vehicles), this build, traces on\n", scale_scenario);
    fmt::print("{:>4} {:>7} {:>3} {:>6} {:>8} {:>9} {:>8} {:>10} {:>10} {:>11} {:>9} {:>5}\n", "N", "bus", "rc", "ticks",
               "run[s]", "x realtm", "cpu[s]", "host us/t", "ecus us/t", "us/t/vehic", "host vcs", "load");
    std::stringstream ss(scale);
    std::string tok;
    while (std::getline(ss, tok, ',')) {
      const int n = std::atoi(tok.c_str());
      if (n < 1) continue;
      const std::string sc = scaled_scenario(scale_scenario, n, base);
      if (sc.empty()) {
        fmt::print("   cannot read the platoon order of {}\n", scale_scenario);
        break;
      }
      for (const char* bus : {"ubus", "inproc"}) {
        const Figures f = run(now, sc, bus, true, false, (base / fmt::format("scale{}-{}", n, bus)).string());
        const auto& rp = f.run_phase;
        double per_tick = 0;
        if (!rp.is_null()) {
          per_tick = rp["host"]["cpu_us_per_tick"].get<double>();
          if (rp["ecus"].is_object()) per_tick += rp["ecus"]["cpu_us_per_tick"].get<double>();
        }
        fmt::print("{:>4} {:>7} {:>3} {:>6} {:>8.2f} {:>9.1f} {:>8.2f} {:>10} {:>10} {:>11.1f} {:>9} {:>5.1f}\n", n, bus,
                   f.rc, f.ticks, f.wall_s - f.planning_s, f.rtf, f.cpu_s, num(rp, "host", "cpu_us_per_tick", "{:.1f}"),
                   num(rp, "ecus", "cpu_us_per_tick", "{:.1f}"), per_tick / n, num(rp, "host", "voluntary_per_tick", "{:.2f}"),
                   f.load);
        std::fflush(stdout);
      }
    }
  }
  // 4. The floor.
  if (scale != "none" && parts.find('4') != std::string::npos) {
    constexpr long kFloorTicks = 20'000;
    fmt::print("\n4. the floor: N processes woken once per tick doing nothing, {} ticks; wall and CPU (all processes) per tick\n",
               kFloorTicks);
    fmt::print("{:>4} {:>22} {:>22} {:>5}\n", "N", "one wake each [us/t]", "one wake for all [us/t]", "load");
    std::stringstream ss(scale);
    std::string tok;
    while (std::getline(ss, tok, ',')) {
      const int n = std::atoi(tok.c_str());
      if (n < 1) continue;
      const double load = load_average();
      const WakeFloor each = measure_wake_floor(n, kFloorTicks, false);
      const WakeFloor all = measure_wake_floor(n, kFloorTicks, true);
      auto cell = [](const WakeFloor& w) {
        return w.ok ? fmt::format("{:.1f} wall {:.1f} cpu", w.wall_us_per_tick, w.cpu_us_per_tick) : std::string("failed");
      };
      fmt::print("{:>4} {:>22} {:>22} {:>5.1f}\n", n, cell(each), cell(all), load);
      std::fflush(stdout);
    }
  }
  fmt::print("\n(outputs in {})\n", base.string());
  return 0;
}
