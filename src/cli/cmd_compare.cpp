// ccflutter compare A.h5 B.h5 [--rtol R] [--atol A]: regression check by physical quantity.
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "ccflutter/io/compare.hpp"
#include "commands.hpp"

namespace ccflutter::cli {

namespace {

// A tolerance: a finite number >= 0 (CLI::NonNegativeNumber lets NaN and 1e400 = inf through).
CLI::Validator finite_non_negative() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        if (text.empty() || end != begin + text.size() || !std::isfinite(v) || v < 0)
          return "'" + text + "' is not a finite number >= 0";
        return "";
      },
      "NUMBER >= 0");
}

Command add_compare(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "compare",
      "Compare two result files by physical quantity; exit 0 if equal within tolerance, 1 if not");
  struct Args {
    std::string a, b;
    io::CompareOptions options;  // defaults rtol 1e-6, atol 1e-9
  };
  auto args = std::make_shared<Args>();
  sub->add_option("A", args->a,
                  "reference result file (HDF5); its velocity grid is the one compared on")
      ->required();
  sub->add_option("B", args->b, "result file to check against A")->required();
  sub->add_option(
         "--rtol", args->options.rtol,
         "relative tolerance: a pair differs when |a - b| > atol + rtol*|b|; rtol = atol = 0 "
         "asks for bit-equal values")
      ->check(finite_non_negative())
      ->capture_default_str();
  sub->add_option(
         "--atol", args->options.atol,
         "absolute tolerance, in each quantity's own units (ft/s or m/s, rad/s, damping ratio)")
      ->check(finite_non_negative())
      ->capture_default_str();
  sub->footer(
      "Compared per case (matched by id; modes by label): status, swept parameters, modes present, "
      "crossings per mode and kind in order (count, velocity, frequency, at_sweep_start), least "
      "damping (damping, velocity, required structural damping), and the damping and frequency "
      "curves (B interpolated linearly onto A's velocities when the grids differ).\n"
      "Exit codes: 0 equal within tolerance; 1 different; 2 a file is missing, not HDF5, not a "
      "ccflutter result file, of an unsupported schema_version, or corrupted; 3 internal error.");
  return {sub, [args] {
            io::ResultFile a, b;
            try {
              a = io::read_result_file(args->a);
              b = io::read_result_file(args->b);
            } catch (const io::ResultFileError& e) {
              std::cerr << "ccflutter compare: " << e.what() << '\n';
              return kInvalidInput;
            }
            const auto comparison = io::compare_results(a, b, args->options);
            std::cout << io::format_comparison(comparison, args->options);
            return comparison.equal ? kOk : kCasesFailed;  // 1: "not equal" (DESIGN §3)
          }};
}
}  // namespace

const bool compare_registered = register_command(70, add_compare);

}  // namespace ccflutter::cli
