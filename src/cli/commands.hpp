#pragma once
// Subcommands of the ccflutter executable. Each registers itself on the CLI11 app and returns
// the process exit code (DESIGN.md §3): 0 ok, 1 some cases failed, 2 invalid input,
// 3 internal or I/O error, 130 interrupted.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace ccflutter::cli {

enum ExitCode { kOk = 0, kCasesFailed = 1, kInvalidInput = 2, kInternalError = 3, kInterrupted = 130 };

/// A registered subcommand: its CLI11 app and what runs it.
struct Command {
  CLI::App* app;
  std::function<int()> run;
};

/// Each cmd_*.cpp registers its subcommand at static initialisation (the files are compiled
/// into the executable, not a library, so none is dropped): `order` sorts them in --help.
using CommandFactory = Command (*)(CLI::App& app);
bool register_command(int order, CommandFactory factory);
/// The registered factories, sorted by order.
std::vector<CommandFactory> registered_commands();

/// An invalid command-line option (exit code 2).
[[noreturn]] void bad_option(const std::string& option, const std::string& message);

/// A finite number, the whole of `text`; otherwise an input error naming the option.
double parse_number(const std::string& option, const std::string& text, const std::string& allowed);

/// Run `body`, mapping exceptions to exit codes and printing them to stderr.
int guarded(const std::function<int()>& body);

/// Parse `ccflutter ARGS...` and run the command: its exit code (main.cpp adds the signal
/// handlers and the check of standard output; the fuzz target calls this directly).
int run_command_line(int argc, char** argv);

}  // namespace ccflutter::cli
