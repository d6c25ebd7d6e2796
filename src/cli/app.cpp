// The ccflutter command line: the registry of subcommands, option helpers, exceptions mapped to
// exit codes, and the parse-and-run of one command line (main.cpp adds the process around it).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "commands.hpp"
#include "process.hpp"
#include "ccflutter/core/error.hpp"
#include "ccflutter/core/version.hpp"

#include <fmt/format.h>

namespace ccflutter::cli {

namespace {
std::vector<std::pair<int, CommandFactory>>& registry() {
  static std::vector<std::pair<int, CommandFactory>> r;
  return r;
}
}  // namespace

bool register_command(int order, CommandFactory factory) {
  registry().emplace_back(order, factory);
  return true;
}

std::vector<CommandFactory> registered_commands() {
  auto r = registry();
  std::stable_sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<CommandFactory> out;
  for (const auto& [order, f] : r) out.push_back(f);
  return out;
}

void bad_option(const std::string& option, const std::string& message) {
  throw InputError(Diagnostic{"", 0, 0, option, message});
}

/// A finite number, the whole of `text`; otherwise an input error naming the option.
double parse_number(const std::string& option, const std::string& text, const std::string& allowed) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = text.empty() || std::isspace(static_cast<unsigned char>(text[0]))
                       ? 0.0
                       : std::strtod(begin, &end);
  if (end == nullptr || end != begin + text.size() || !std::isfinite(v)) {
    bad_option(option, fmt::format("'{}' is not a number; allowed: {}", text, allowed));
  }
  return v;
}

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    for (const auto& d : e.diagnostics()) std::cerr << d.str() << '\n';
    return kInvalidInput;
  } catch (const IoError& e) {
    std::cerr << "ccflutter: " << describe(e) << '\n';
    return kInternalError;
  } catch (const std::exception& e) {
    std::cerr << "ccflutter: internal error: " << describe(e) << '\n';
    return kInternalError;
  } catch (...) {
    std::cerr << "ccflutter: internal error: an exception of unknown type\n";
    return kInternalError;
  }
}

int run_command_line(int argc, char** argv) {
  CLI::App app{
      "ccflutter: aeroelastic stability of aircraft with circulation-control wings.\n"
      "Root loci of the modes against airspeed, flutter and divergence points, batch studies."};
  app.set_version_flag("--version", std::string(ccflutter::software_version()) + " (" +
                                        ccflutter::git_commit() + ") numerics " +
                                        ccflutter::numerics_hash());
  app.require_subcommand(1);
  std::vector<Command> commands;
  for (const auto factory : registered_commands()) commands.push_back(factory(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kInvalidInput;
  }
  for (const auto& c : commands)
    if (c.app->parsed()) return guarded(c.run);
  return kInvalidInput;
}

}  // namespace ccflutter::cli
