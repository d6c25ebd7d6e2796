// libFuzzer target of the command line (scripts/ci_hardening.sh fuzz): the input is split at
// newlines into the arguments of `ccflutter ARGS...` and run as the executable would, except
// that `run` always gets --dry-run (nothing is computed or written) and `merge` (it writes) and
// `modes` (see kAllowed) are left out. Whatever the options (numbers out of range, odd paths, repeated or missing
// values), the command must end with an exit code of DESIGN §3 and never with an internal
// error: an uncaught std::out_of_range or filesystem_error, a crash or a sanitizer report.
//
// Seeds: fuzz/corpus_cli/*.txt. Paths are relative to the source folder (the fuzzer runs
// there); standard input is /dev/null; the parsed-table cache is off.
#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "../src/cli/commands.hpp"

namespace {

// `modes` is left out too: a fuzzed --set can ask for a 15 000-DOF eigenproblem (seconds).
const char* const kAllowed[] = {"validate", "run", "summary", "compare", "airfoil", "aero"};
constexpr std::size_t kMaxArgs = 24;
constexpr std::size_t kMaxArgBytes = 200;

void setup_once() {
  static bool done = false;
  if (done) return;
  done = true;
  if (::chdir(CCFLUTTER_SOURCE_DIR) != 0) std::abort();
  const int null_in = ::open("/dev/null", O_RDONLY);
  const int null_out = ::open("/dev/null", O_WRONLY);
  if (null_in < 0 || null_out < 0 || ::dup2(null_in, 0) < 0 || ::dup2(null_out, 1) < 0) std::abort();
  ::setenv("CCFLUTTER_TABLE_CACHE", "", 1);  // no files written for tables
}

std::vector<std::string> arguments(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args;
  std::string current;
  for (std::size_t i = 0; i < size && args.size() < kMaxArgs; ++i) {
    const char ch = static_cast<char>(data[i]);
    if (ch == '\n') {
      args.push_back(current);
      current.clear();
    } else if (current.size() < kMaxArgBytes) {
      current += ch;
    }
  }
  if (!current.empty() && args.size() < kMaxArgs) args.push_back(current);
  return args;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  setup_once();
  std::vector<std::string> args = arguments(data, size);
  if (args.empty()) return 0;
  // The first argument picks a command: a known one as written, anything else by its first byte.
  bool known = false;
  for (const char* c : kAllowed) known = known || args[0] == c;
  if (!known) {
    const auto pick = args[0].empty() ? 0u : static_cast<unsigned char>(args[0][0]);
    args.insert(args.begin(), kAllowed[pick % (sizeof kAllowed / sizeof *kAllowed)]);
  }
  if (args[0] == "run") args.insert(args.begin() + 1, "--dry-run");

  std::vector<char*> argv;
  std::string program = "ccflutter";
  argv.push_back(program.data());
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  std::ostringstream err, out;
  std::streambuf* const old_err = std::cerr.rdbuf(err.rdbuf());
  std::streambuf* const old_out = std::cout.rdbuf(out.rdbuf());
  const int code = ccflutter::cli::run_command_line(static_cast<int>(argv.size()) - 1, argv.data());
  std::cerr.rdbuf(old_err);
  std::cout.rdbuf(old_out);

  const std::string messages = err.str();
  const bool contract_code = code == 0 || code == 1 || code == 2 || code == 3 || code == 130;
  // An internal error is the line app.cpp starts with "ccflutter: internal error:"; the words
  // alone may be an echo of the fuzzed arguments ("not expected: buinternal errorild...").
  const std::string internal = "ccflutter: internal error:";
  const bool internal_error = messages.rfind(internal, 0) == 0 ||
                              messages.find("\n" + internal) != std::string::npos;
  if (!contract_code || internal_error) {
    std::fprintf(stderr, "ccflutter exit code %d for:", code);
    for (const auto& a : args) std::fprintf(stderr, " [%s]", a.c_str());
    std::fprintf(stderr, "\n%s\n", messages.c_str());
    std::abort();
  }
  return 0;
}
