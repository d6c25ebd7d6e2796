// ccflutter: aeroelastic stability (flutter) studies of aircraft with circulation-control wings.
#include <malloc.h>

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

// Start-up (issue 14): a page touched for the first time is the dearest thing a short process
// does on a virtual machine (some 10 us a fault here). glibc maps each allocation over 128 KiB
// afresh and unmaps it when freed: the airfoil table's 387 kB text, its cache file, HDF5's
// 512 kB metadata cache, the result image, each on new pages. Kept in the heap, freed memory is
// used again: 170 fewer page faults in a one-case run (of 1500). Larger blocks (big result
// images) are still mapped apart, and memory above 64 MiB free is returned to the system.
void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ccflutter::cli;
  keep_freed_memory();
  install_signal_handlers();
  check_standard_output();
  return finished(run_command_line(argc, argv));
}
