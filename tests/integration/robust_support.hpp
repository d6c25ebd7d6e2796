#pragma once
// Helpers for the robustness tests (tests/integration/test_robust_*.cpp): the executable started
// with limits, environment, redirections and signals; small file systems for full disks; the
// check that no temporary is left behind.

#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "../test_support.hpp"

namespace ccflutter::testing {

namespace fs = std::filesystem;

/// Inputs of the robustness tests.
inline const std::string kRepo = CCFLUTTER_SOURCE_DIR;
inline const std::string kCheap = kRepo + "/tests/data/robust/cheap.yaml";
inline const std::string kMany = kRepo + "/tests/data/robust/many_sections.yaml";

/// How to start `ccflutter ARGS...`.
struct Launch {
  std::vector<std::string> args;
  std::string stdin_path = "/dev/null";
  std::string stdout_path;  ///< "" = captured in RunResult::out
  std::vector<std::pair<std::string, std::string>> env;  ///< set in the child
  long long file_size_limit = -1;                       ///< RLIMIT_FSIZE [bytes], -1 = none
  long long memory_limit = -1;                          ///< RLIMIT_AS [bytes], -1 = none
  std::string cwd = CCFLUTTER_SOURCE_DIR;
};

/// A started ccflutter process.
class Child {
 public:
  explicit Child(const Launch& l) {
    static int counter = 0;
    const auto dir = fs::temp_directory_path();
    const std::string tag = std::to_string(::getpid()) + "_r" + std::to_string(counter++);
    out_ = (dir / ("ccf_rout_" + tag)).string();
    err_ = (dir / ("ccf_rerr_" + tag)).string();
    captured_ = l.stdout_path.empty();
    start_ = std::chrono::steady_clock::now();
    pid_ = ::fork();
    if (pid_ == 0) exec(l);
  }
  ~Child() {
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    std::error_code ec;
    fs::remove(out_, ec);
    fs::remove(err_, ec);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  /// What it has written to stderr so far.
  std::string err_so_far() const { return slurp(err_); }
  void signal(int sig) const { ::kill(pid_, sig); }
  /// Whether it has installed a handler for `sig` (the SigCgt mask of /proc/<pid>/status): before
  /// main() has run, a signal takes its default action whatever the program does about it.
  bool catches(int sig) const {
    std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("SigCgt:", 0) == 0)
        return (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1ULL;
    return false;
  }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  /// Whether it has ended (without reaping it).
  bool running() const {
    siginfo_t info{};
    return ::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
           info.si_pid == 0;
  }
  /// Wait at most `timeout` seconds (then SIGKILL: RunResult::signal 9).
  RunResult wait(double timeout) {
    RunResult r;
    int status = 0;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    for (;;) {
      const pid_t w = ::waitpid(pid_, &status, WNOHANG);
      if (w == pid_) break;
      if (std::chrono::steady_clock::now() > until) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    waited_ = true;
    if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    if (captured_) r.out = slurp(out_);
    r.err = slurp(err_);
    return r;
  }

 private:
  [[noreturn]] void exec(const Launch& l) const {
    if (::chdir(l.cwd.c_str()) != 0) ::_exit(99);
    const auto redirect = [](const std::string& path, int fd, int flags) {
      const int f = ::open(path.c_str(), flags, 0644);
      if (f < 0 || ::dup2(f, fd) < 0) ::_exit(97);
      ::close(f);
    };
    redirect(l.stdin_path, 0, O_RDONLY);
    redirect(captured_ ? out_ : l.stdout_path, 1, O_WRONLY | O_CREAT | O_TRUNC);
    redirect(err_, 2, O_WRONLY | O_CREAT | O_TRUNC);
    for (const auto& [k, v] : l.env) ::setenv(k.c_str(), v.c_str(), 1);
    if (l.file_size_limit >= 0) {
      const rlimit lim{static_cast<rlim_t>(l.file_size_limit), static_cast<rlim_t>(l.file_size_limit)};
      ::setrlimit(RLIMIT_FSIZE, &lim);
    }
    if (l.memory_limit >= 0) {
      const rlimit lim{static_cast<rlim_t>(l.memory_limit), static_cast<rlim_t>(l.memory_limit)};
      ::setrlimit(RLIMIT_AS, &lim);
    }
    std::vector<char*> argv{const_cast<char*>(CCFLUTTER_EXECUTABLE)};
    for (const auto& a : l.args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(CCFLUTTER_EXECUTABLE, argv.data());
    ::_exit(98);
  }

  pid_t pid_ = -1;
  std::string out_, err_;
  bool captured_ = true, waited_ = false;
  std::chrono::steady_clock::time_point start_;
};

inline RunResult launch(const Launch& l, double timeout = 120) { return Child(l).wait(timeout); }
inline RunResult launch(const std::vector<std::string>& args, double timeout = 120) {
  Launch l;
  l.args = args;
  return launch(l, timeout);
}

/// Temporaries ("<name>.tmp.<digits>") anywhere under `dir`: there must be none once a run has
/// ended normally or by SIGINT/SIGTERM.
inline std::vector<std::string> temporaries_under(const fs::path& dir) {
  static const std::regex temporary(R"(.+\.tmp\.[0-9]+)");
  std::vector<std::string> found;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return found;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (std::regex_match(it->path().filename().string(), temporary)) found.push_back(it->path().string());
  return found;
}

/// Wait until `pred()` or `timeout` seconds.
template <class P>
bool eventually(P&& pred, double timeout) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}

/// A small tmpfs mounted on a fresh folder (root on a machine that allows mounting); nullopt
/// elsewhere, and the tests use RLIMIT_FSIZE and /dev/full instead. Unmounted on destruction.
class SmallFileSystem {
 public:
  static std::optional<SmallFileSystem> mount(const fs::path& dir, long kilobytes) {
    fs::create_directories(dir);
    const std::string options = "size=" + std::to_string(kilobytes) + "k";
    if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) != 0) return std::nullopt;
    return SmallFileSystem(dir, options);
  }
  SmallFileSystem(SmallFileSystem&& o) noexcept : dir_(std::move(o.dir_)), options_(o.options_) {
    o.dir_.clear();
  }
  ~SmallFileSystem() {
    if (!dir_.empty()) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  const fs::path& path() const { return dir_; }
  /// Make it read-only (false if the system refuses).
  bool make_read_only() const {
    return ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, options_.c_str()) == 0;
  }
  /// Fill it up: a file taking all free space.
  void fill() const {
    const int fd = ::open((dir_ / "filler").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const std::string block(4096, 'x');
    while (fd >= 0 && ::write(fd, block.data(), block.size()) > 0) {
    }
    if (fd >= 0) ::close(fd);
  }

 private:
  SmallFileSystem(fs::path dir, std::string options) : dir_(std::move(dir)), options_(std::move(options)) {}
  fs::path dir_;
  std::string options_;
};

inline std::string quote(const fs::path& p) {
  std::string out = "'";
  for (const char ch : p.string()) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

}  // namespace ccflutter::testing
