#include "sim_host/results/staged_folder.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <fmt/format.h>

namespace gw::sim {

namespace fs = std::filesystem;

namespace {

// --out as given, without trailing separators ("." and ".." made absolute, a symbolic link
// followed: the folder it names is what is replaced).
fs::path target_of(const std::string& dir) {
  std::string d = dir;
  while (d.size() > 1 && d.back() == '/') d.pop_back();
  fs::path p(d);
  std::error_code ec;
  if (p.filename() == "." || p.filename() == "..") {
    p = fs::absolute(p, ec).lexically_normal();
    std::string s = p.string();
    while (s.size() > 1 && s.back() == '/') s.pop_back();
    p = s;
  }
  if (fs::is_symlink(p, ec)) {
    const fs::path c = fs::canonical(p, ec);
    if (!ec) p = c;
  }
  return p;
}

fs::path sibling(const fs::path& p, const std::string& suffix) {
  return p.parent_path() / (p.filename().string() + suffix);
}

std::string os_error() { return std::strerror(errno); }

}  // namespace

std::string StagedFolder::check(const std::string& final_dir) {
  if (final_dir.empty()) return "empty path";
  const fs::path p = target_of(final_dir);
  if (p.filename().empty()) return "is the root folder: a results folder is written beside --out, give one below it";
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  if (fs::exists(p, ec)) {
    if (!fs::is_directory(p, ec)) return "exists and is not a directory";
    struct stat self {}, up {};
    if (::stat(p.c_str(), &self) == 0 && ::stat(parent.c_str(), &up) == 0 && self.st_dev != up.st_dev)
      return "is a mount point: a run writes its folder beside --out and renames it into place, which cannot cross "
             "file systems; give a folder inside it";
    const bool empty = fs::is_empty(p, ec);
    if (!empty && !fs::exists(p / "summary.json", ec))
      return "exists and is not a results folder (no summary.json); a run replaces --out as a whole, so give a new "
             "folder or an earlier run's results folder";
    if (::access(p.c_str(), W_OK | X_OK) != 0) return fmt::format("cannot replace the folder: {}", os_error());
  }
  fs::create_directories(parent, ec);
  if (ec) return fmt::format("cannot create the directory: {}", ec.message());
  // The staging folder goes beside --out: try it.
  const fs::path probe = sibling(p, fmt::format(".partial-{}-check", ::getpid()));
  if (::mkdir(probe.c_str(), 0777) == 0) {
    ::rmdir(probe.c_str());
  } else if (errno != EEXIST) {
    return fmt::format("cannot create the directory: {} (a run writes its folder beside --out, in {}, and renames "
                       "it into place)",
                       os_error(), parent.string());
  }
  return {};
}

std::string StagedFolder::open(const std::string& final_dir) {
  if (std::string e = check(final_dir); !e.empty()) return e;
  const fs::path p = target_of(final_dir);
  for (int k = 1; k <= 100; ++k) {
    const fs::path s = sibling(p, k == 1 ? fmt::format(".partial-{}", ::getpid()) : fmt::format(".partial-{}-{}", ::getpid(), k));
    if (::mkdir(s.c_str(), 0777) == 0) {
      staging_ = s.string();
      final_ = p.string();
      done_ = false;
      return {};
    }
    if (errno != EEXIST) return fmt::format("cannot create the directory: {}", os_error());
  }
  return fmt::format("cannot create the directory: {}.partial-{}…: all names taken", p.string(), ::getpid());
}

std::string StagedFolder::swap_into_place(const std::string& staging, const std::string& final_dir, bool exchange) {
  std::error_code ec;
  if (!fs::exists(final_dir, ec)) {
    if (std::rename(staging.c_str(), final_dir.c_str()) == 0) return {};
    if (errno != EEXIST && errno != ENOTEMPTY)
      return fmt::format("cannot move {} to {}: {}", staging, final_dir, os_error());
    // created meanwhile: replace it as below
  }
  const std::string aside = sibling(fs::path(final_dir), fmt::format(".previous-{}", ::getpid())).string();
  if (exchange) {
    if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, final_dir.c_str(), RENAME_EXCHANGE) == 0) {
      // The new result is in place; the previous one is at the staging path: under its own
      // name while it is removed.
      const std::string old = std::rename(staging.c_str(), aside.c_str()) == 0 ? aside : staging;
      fs::remove_all(old, ec);
      if (ec) return fmt::format("the new result is in {}, but the previous one could not be removed from {}: {}", final_dir, old,
                                 ec.message());
      return {};
    }
    if (errno != EINVAL && errno != ENOSYS && errno != EOPNOTSUPP)
      return fmt::format("cannot move {} into place at {}: {}", staging, final_dir, os_error());
  }
  if (std::rename(final_dir.c_str(), aside.c_str()) != 0)
    return fmt::format("cannot move the previous result {} aside to {}: {}", final_dir, aside, os_error());
  if (std::rename(staging.c_str(), final_dir.c_str()) != 0) {
    const std::string why = os_error();
    (void)std::rename(aside.c_str(), final_dir.c_str());
    return fmt::format("cannot move {} to {}: {}", staging, final_dir, why);
  }
  fs::remove_all(aside, ec);
  if (ec) return fmt::format("the new result is in {}, but the previous one could not be removed from {}: {}", final_dir, aside,
                             ec.message());
  return {};
}

std::string StagedFolder::commit() {
  std::string e = swap_into_place(staging_, final_, true);
  if (e.empty()) done_ = true;
  return e;
}

std::string StagedFolder::keep_incomplete(std::string& error) {
  const std::string target = final_ + ".incomplete";
  std::error_code ec;
  fs::remove_all(target, ec);  // an earlier failed run's
  if (std::rename(staging_.c_str(), target.c_str()) != 0) {
    error = fmt::format("cannot move {} to {}: {}", staging_, target, os_error());
    return {};
  }
  done_ = true;
  return target;
}

void StagedFolder::discard() {
  if (staging_.empty() || done_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  done_ = true;
}

}  // namespace gw::sim
