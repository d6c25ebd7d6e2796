#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "ccflutter/stability/model_builder.hpp"
#include "ccflutter/study/loader.hpp"

namespace ccflutter::cli {

namespace {

nlohmann::json modes_json(const structure::ModalBasis& basis) {
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& m : basis.modes)
    modes.push_back({{"label", m.label},
                     {"frequency", m.frequency},
                     {"frequency_hz", m.frequency / (2.0 * units::kPi)},
                     {"kind", structure::to_string(m.kind)},
                     {"bending_fraction", m.bending_fraction}});
  return modes;
}

void print_table(const std::string& id, const structure::ModalBasis& basis) {
  std::cout << fmt::format("{}:\n  {:<6} {:>12} {:>10}  {}\n", id, "mode", "rad/s", "Hz",
                           "dominant motion");
  for (const auto& m : basis.modes) {
    const std::string motion =
        m.kind == structure::ModeKind::Rigid
            ? (m.label == "PL" ? "rigid plunge" : "rigid pitch")
            : fmt::format("{} ({:.0f} % of strain energy in bending)", structure::to_string(m.kind),
                          100.0 * m.bending_fraction);
    std::cout << fmt::format("  {:<6} {:>12.4f} {:>10.4f}  {}\n", m.label, m.frequency,
                             m.frequency / (2.0 * units::kPi), motion);
  }
}

}  // namespace

namespace {
Command add_modes(CLI::App& app) {
  auto* sub = app.add_subcommand("modes", "In-vacuo modes of each case: label, frequency, motion");
  auto file = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto json = std::make_shared<bool>(false);
  sub->add_option("FILE", *file, "aircraft config or study YAML")->required();
  sub->add_option("--set", *sets, "override key.path=value (YAML value) in every case");
  sub->add_flag("--json", *json, "JSON on stdout");
  return {sub, [file, sets, json] {
            study::InputCache cache;
            const auto loaded = study::load_and_validate(*file, *sets, cache);
            nlohmann::json cases = nlohmann::json::array();
            for (std::size_t i = 0; i < loaded.configs.size(); ++i) {
              const auto& id = loaded.study.cases[i].id;
              const auto structural = stability::build_structure(loaded.configs[i].definition);
              if (*json) cases.push_back({{"id", id}, {"modes", modes_json(structural.basis)}});
              else print_table(id, structural.basis);
            }
            if (*json) {
              nlohmann::json out = {{"modes", cases.empty() ? nlohmann::json::array() : cases[0]["modes"]},
                                    {"cases", cases}};
              std::cout << out.dump(1) << '\n';
            }
            return kOk;
          }};
}

}  // namespace

const bool modes_registered = register_command(40, add_modes);

}  // namespace ccflutter::cli
