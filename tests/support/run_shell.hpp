// Runs a shell command for a test and returns what it printed on stdout, with its exit status.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace gw::test {

inline std::string run_shell(const std::string& cmd, int& status) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (p != nullptr && std::fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  status = p != nullptr ? WEXITSTATUS(pclose(p)) : -1;
  return out;
}

}  // namespace gw::test
