// One `greenwave run --faults …` on the short scenario (tests/bus_run/short.toml) as a child
// process, and its results: exit code, output, summary.json and bus_report.json.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace gw::test {

namespace fs = std::filesystem;

struct Faulted {
  int code = -1;
  std::string out;
  fs::path dir;
  nlohmann::json summary, report;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline fs::path faulted_dir(const std::string& name) {
  return fs::temp_directory_path() / fmt::format("gw_faults_{}_{}", name, ::getpid());
}

// The run's results: in out when it finished, in out.incomplete when it failed or was
// interrupted (greenwave leaves --out as it was then).
inline void read_results(Faulted& r) {
  r.out = slurp(r.dir / "log");
  const fs::path d = fs::exists(r.dir / "out.incomplete") ? r.dir / "out.incomplete" : r.dir / "out";
  if (fs::exists(d / "summary.json")) r.summary = nlohmann::json::parse(slurp(d / "summary.json"));
  if (fs::exists(d / "bus_report.json")) r.report = nlohmann::json::parse(slurp(d / "bus_report.json"));
}

// `extra`: further options, e.g. "--clock realtime"; no faults: a fault-free run (no --seed).
inline Faulted run(const std::string& name, const std::string& faults, std::uint64_t seed = 1,
                   const std::string& bus = "inproc", const std::string& extra = "") {
  Faulted r;
  r.dir = faulted_dir(name);
  fs::remove_all(r.dir);
  fs::create_directories(r.dir);
  const std::string cmd =
      fmt::format("{} run --scenario {} --out {} --bus {} --no-plots --progress 0{} {} > {} 2>&1", GW_GREENWAVE,
                  GW_SHORT_SCENARIO, (r.dir / "out").string(), bus,
                  faults.empty() ? std::string() : fmt::format(" --seed {} --faults '{}'", seed, faults), extra,
                  (r.dir / "log").string());
  const int st = std::system(cmd.c_str());
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  read_results(r);
  return r;
}

inline int total(const nlohmann::json& summary, const char* key) {
  int n = 0;
  for (const auto& v : summary["vehicles"]) n += v[key].get<int>();
  return n;
}

inline void cleanup(const Faulted& r) {
  if (!::testing::Test::HasFailure()) fs::remove_all(r.dir);
}

// A run that greenwave must refuse: exit 2 and `text` in its output; its directory removed.
inline void expect_refused(const std::string& name, const std::string& faults, const std::string& text,
                           const std::string& bus = "inproc") {
  const Faulted r = run(name, faults, 1, bus);
  EXPECT_EQ(r.code, 2) << name;
  EXPECT_NE(r.out.find(text), std::string::npos) << name << ": " << r.out;
  cleanup(r);
}

}  // namespace gw::test
