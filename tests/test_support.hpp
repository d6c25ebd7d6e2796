#pragma once
// Helpers for tests that drive the ccflutter executable.

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ccflutter::testing {

struct RunResult {
  int exit_code = -1;   ///< -1 when killed by a signal
  int signal = 0;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Replace the file's content with `bytes`.
inline void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

inline std::filesystem::path temp_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("ccflutter_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Run `ccflutter <args>` (args already shell-quoted), from the source directory.
inline RunResult run_cli(const std::string& args, int timeout_seconds = 120) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::string out = (dir / ("ccf_out_" + tag)).string();
  const std::string err = (dir / ("ccf_err_" + tag)).string();
  const std::string cmd = "cd '" CCFLUTTER_SOURCE_DIR "' && timeout -s KILL " +
                          std::to_string(timeout_seconds) + " '" CCFLUTTER_EXECUTABLE "' " + args +
                          " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  RunResult r;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  // `timeout -s KILL` reports a killed child as 137
  if (r.exit_code == 137) r.signal = 9;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

}  // namespace ccflutter::testing
