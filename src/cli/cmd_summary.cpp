// ccflutter summary OUT.h5 [--json]: per case parameters, modes, crossings, least damping.
#include <iostream>

#include "ccflutter/io/summary.hpp"
#include "ccflutter/study/conditions.hpp"
#include "commands.hpp"

namespace ccflutter::cli {

namespace {
Command add_summary(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "summary", "Per case of a result file: parameters, modes, crossings, least damping");
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  sub->add_option("FILE", *file,
                  "result file (HDF5) written by `ccflutter run` or `ccflutter merge`")
      ->required();
  sub->add_flag(
      "--json", *json,
      "print the machine-readable summary (\"schema\": \"ccflutter-summary\", \"version\": 1; "
      "DESIGN.md §3) instead of tables");
  sub->footer(
      "Exit codes: 0 printed; 2 FILE is missing, not HDF5, not a ccflutter result file, of an "
      "unsupported schema_version, or corrupted; 3 internal error.");
  return {sub, [file, json] {
            io::ResultFile result;
            try {
              result = io::read_result_file(*file);
            } catch (const io::ResultFileError& e) {
              std::cerr << "ccflutter summary: " << e.what() << '\n';
              return kInvalidInput;
            }
            study::fill_missing_conditions(result);  // EAS of files written before conditions
            if (*json)
              std::cout << io::summary_json(result).dump(2) << '\n';
            else
              std::cout << io::summary_text(result);
            return kOk;
          }};
}
}  // namespace

const bool summary_registered = register_command(60, add_summary);

}  // namespace ccflutter::cli
