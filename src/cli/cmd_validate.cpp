#include <iostream>

#include "commands.hpp"
#include "ccflutter/study/loader.hpp"
#include "ccflutter/study/plan_checks.hpp"

namespace ccflutter::cli {

namespace {
Command add_validate(CLI::App& app) {
  auto* sub = app.add_subcommand("validate", "Parse and check a config or study, and every airspeed of every case; list every problem");
  auto file = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  sub->add_option("FILE", *file, "aircraft config or study YAML")->required();
  sub->add_option("--set", *sets, "override key.path=value (YAML value) in every case");
  return {sub, [file, sets] {
            study::InputCache cache;
            const auto loaded = study::load_and_validate(*file, *sets, cache);
            // Cases that will fail at an airspeed of their sweep (study/plan_checks.hpp): exit 2.
            const auto problems = study::plan_problems(loaded);
            if (!problems.empty()) study::throw_plan_problems(problems, loaded.configs.size());
            std::cout << *file << ": " << loaded.configs.size()
                      << (loaded.configs.size() == 1 ? " case" : " cases") << ", valid\n";
            return kOk;
          }};
}

}  // namespace

const bool validate_registered = register_command(10, add_validate);

}  // namespace ccflutter::cli
