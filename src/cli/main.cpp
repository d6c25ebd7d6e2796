// ccflutter: aeroelastic stability (flutter) studies of aircraft with circulation-control wings.
#include <iostream>
#include <string>

#include "commands.hpp"
#include "process.hpp"

namespace {

// The exit code once standard output is flushed: a lost write (a full disk, /dev/full) is an
// I/O error, whatever the command thought it printed.
int finished(int code) {
  using namespace ccflutter::cli;
  const std::string problem = standard_output_problem();
  if (problem.empty() || code == kInterrupted) return code;
  std::cerr << "ccflutter: cannot write the standard output: " << problem << '\n';
  return kInternalError;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ccflutter::cli;
  install_signal_handlers();
  check_standard_output();
  return finished(run_command_line(argc, argv));
}
