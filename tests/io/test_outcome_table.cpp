// Outcome tables (io/outcome_table.hpp, docs/OUTCOMES.md): values from known crossings, EAS,
// storage in the result file, CSV/JSON, the --where filter and merging design tables.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "../../src/io/outcome_h5.hpp"
#include "../test_support.hpp"
#include "ccflutter/core/atmosphere.hpp"
#include "ccflutter/io/hdf5.hpp"
#include "ccflutter/io/merge.hpp"
#include "ccflutter/io/outcome_table.hpp"
#include "ccflutter/io/result_file.hpp"

using namespace ccflutter;
using namespace ccflutter::io;
using ccflutter::testing::temp_dir;
using stability::CaseStatus;
using stability::CrossingKind;

namespace {

const double kRhoSeaLevelUS = isa(0.0, UnitSystem::US).density;

// Case 0: US, a quarter of the sea-level density (EAS = TAS / 2), three modes:
//   1B flutters 100-300 and again 500-800; 2B diverges at 400 and SP flutters at 900, both to the
//   end of the sweep. Case 1 failed.
ResultFile outcome_file() {
  ResultFile f;
  f.study_name = "outcomes";
  f.study_yaml = "study: outcomes\n";
  f.swept_keys = {"wing.sweep", "label"};
  ResultCase a;
  a.index = 0;
  a.id = "a";
  a.key = "k0";
  a.parameters = {{"wing.sweep", "45"}, {"label", "base, aft"}};
  a.conditions = {kRhoSeaLevelUS * 0.25, 1116.45, 0.01};
  auto& r = a.result;
  r.units = UnitSystem::US;
  r.velocity = {60, 1000};
  r.mach = {0.05, 0.9};
  r.mode_label = {"SP", "1B", "2B"};
  r.natural_frequency = {0.0, 18.0, 60.0};
  r.crossings = {{"1B", CrossingKind::FlutterOnset, 500.0, 19.0, 0.45, -0.01, false},
                 {"2B", CrossingKind::DivergenceOnset, 400.0, 0.0, 0.36, 0.0, false},
                 {"1B", CrossingKind::FlutterOnset, 100.0, 18.5, 0.09, -0.01, false},
                 {"1B", CrossingKind::FlutterRecovery, 800.0, 19.5, 0.72, -0.01, false},
                 {"SP", CrossingKind::FlutterOnset, 900.0, 2.0, 0.81, -0.01, false},
                 {"1B", CrossingKind::FlutterRecovery, 300.0, 18.7, 0.27, -0.01, false}};
  r.min_damping = {{"SP", 0.3, 60.0, 0.0}, {"1B", -0.04, 200.0, 0.04}, {"2B", 0.02, 350.0, 0.0}};
  ResultCase b;
  b.index = 1;
  b.id = "b";
  b.key = "k1";
  b.parameters = {{"wing.sweep", "0"}, {"label", "other"}};
  b.result.status = CaseStatus::Failed;
  b.result.units = UnitSystem::US;
  b.result.message = "did not converge";
  f.cases = {a, b};
  f.study_cases = 2;
  return f;
}

const TableColumn& col(const OutcomeTable& t, const std::string& name) {
  const TableColumn* c = t.find(name);
  INFO("column " << name);
  REQUIRE(c != nullptr);
  return *c;
}

double num(const OutcomeTable& t, const std::string& name, std::size_t row) {
  return col(t, name).numbers.at(row);
}

std::string txt(const OutcomeTable& t, const std::string& name, std::size_t row) {
  return col(t, name).texts.at(row);
}

const OutcomeTable& table(const std::vector<OutcomeTable>& all, const std::string& name) {
  for (const auto& t : all)
    if (t.name == name) return t;
  FAIL("no table " << name);
  throw 0;
}

}  // namespace

TEST_CASE("the modes table: first onset, last recovery, counts, EAS with the case's density",
          "[io][outcomes]") {
  const auto tables = outcome_tables(outcome_file());
  const OutcomeTable& m = table(tables, "modes");
  REQUIRE(m.rows() == 3);  // the failed case has no mode rows
  CHECK(txt(m, "mode", 1) == "1B");
  CHECK(txt(m, "case_id", 1) == "a");
  CHECK(num(m, "case_index", 1) == 0);
  CHECK(num(m, "wing.sweep", 1) == 45);
  CHECK(txt(m, "label", 1) == "base, aft");
  CHECK(num(m, "flutter_onset_tas", 1) == 100);
  CHECK(num(m, "flutter_onset_eas", 1) == 50);  // sqrt(1/4) exactly
  CHECK(num(m, "flutter_onset_mach", 1) == 0.09);
  CHECK(num(m, "flutter_onset_frequency", 1) == 18.5);
  CHECK(num(m, "flutter_onset_at_sweep_start", 1) == 0);
  CHECK(num(m, "flutter_recovery_tas", 1) == 800);  // the last one
  CHECK(num(m, "flutter_recovery_eas", 1) == 400);
  CHECK(num(m, "flutter_recovery_frequency", 1) == 19.5);
  CHECK(num(m, "flutter_onsets", 1) == 2);
  CHECK(num(m, "flutter_unstable_at_end", 1) == 0);
  CHECK(num(m, "min_damping", 1) == -0.04);
  CHECK(num(m, "min_damping_eas", 1) == 100);
  CHECK(num(m, "required_structural_damping", 1) == 0.04);
  CHECK(num(m, "structural_damping", 1) == 0.01);
  CHECK(std::isnan(num(m, "divergence_onset_tas", 1)));
  CHECK(num(m, "divergence_onset_tas", 2) == 400);
  CHECK(num(m, "divergence_onset_eas", 2) == 200);
  CHECK(num(m, "divergence_onsets", 2) == 1);
  CHECK(num(m, "divergence_unstable_at_end", 2) == 1);
  CHECK(num(m, "flutter_onset_tas", 0) == 900);  // SP
  CHECK(num(m, "flutter_onsets", 0) == 1);
  CHECK(num(m, "flutter_unstable_at_end", 0) == 1);
  CHECK(std::isnan(num(m, "flutter_recovery_tas", 0)));
  CHECK(std::isnan(num(m, "flutter_onset_tas", 2)));  // 2B never flutters
  CHECK(num(m, "flutter_onsets", 2) == 0);
  CHECK(col(m, "flutter_onset_tas").units == "ft/s");
  CHECK(col(m, "flutter_onset_mach").units == "1");
  CHECK(col(m, "flutter_onset_frequency").units == "rad/s");
  CHECK(col(m, "wing.sweep").units == "config");
  CHECK(col(m, "label").kind == TableColumn::Kind::Text);
}

TEST_CASE("the cases table: the first instability of any mode, a failed case keeps its row",
          "[io][outcomes]") {
  const auto all_c = outcome_tables(outcome_file());
  const OutcomeTable& c = table(all_c, "cases");
  REQUIRE(c.rows() == 2);
  CHECK(txt(c, "first_instability_kind", 0) == "flutter_onset");
  CHECK(txt(c, "first_instability_mode", 0) == "1B");
  CHECK(num(c, "first_instability_tas", 0) == 100);
  CHECK(num(c, "first_instability_eas", 0) == 50);
  CHECK(txt(c, "first_divergence_mode", 0) == "2B");
  CHECK(num(c, "first_divergence_tas", 0) == 400);
  CHECK(num(c, "max_required_structural_damping", 0) == 0.04);
  CHECK(txt(c, "max_required_mode", 0) == "1B");
  CHECK(txt(c, "least_damped_mode", 0) == "1B");
  CHECK(num(c, "density", 0) == kRhoSeaLevelUS * 0.25);
  CHECK(col(c, "density").units == "slug/ft^3");
  CHECK(num(c, "velocity_max", 0) == 1000);
  CHECK(txt(c, "status", 1) == "failed");
  CHECK(txt(c, "first_instability_kind", 1) == "");
  CHECK(txt(c, "message", 1) == "did not converge");
  CHECK(std::isnan(num(c, "first_instability_tas", 1)));
}

TEST_CASE("the events table numbers the occurrences of each mode and kind by airspeed",
          "[io][outcomes]") {
  const auto all_e = outcome_tables(outcome_file());
  const OutcomeTable& e = table(all_e, "events");
  REQUIRE(e.rows() == 6);
  // by mode label order (SP, 1B, 2B), each by airspeed
  CHECK(txt(e, "mode", 0) == "SP");
  CHECK(txt(e, "mode", 1) == "1B");
  CHECK(num(e, "tas", 1) == 100);
  CHECK(num(e, "occurrence", 1) == 1);
  CHECK(txt(e, "kind", 2) == "flutter_recovery");
  CHECK(num(e, "tas", 3) == 500);
  CHECK(num(e, "occurrence", 3) == 2);
  CHECK(num(e, "eas", 3) == 250);
  CHECK(num(e, "tas", 4) == 800);
  CHECK(num(e, "occurrence", 4) == 2);
  CHECK(txt(e, "mode", 5) == "2B");
}

TEST_CASE("case_outcome gives what the tables show, unknown columns are errors", "[io][outcomes]") {
  const ResultFile f = outcome_file();
  CHECK(case_outcome(f.cases[0], "required_structural_damping", "1B") == 0.04);
  CHECK(case_outcome(f.cases[0], "flutter_recovery_eas", "1B") == 400);
  CHECK(std::isnan(case_outcome(f.cases[0], "flutter_onset_tas", "3T")));  // no such mode
  CHECK(std::isnan(case_outcome(f.cases[1], "flutter_onset_tas", "1B")));  // failed
  CHECK(case_outcome(f.cases[0], "first_instability_tas", "") == 100);
  CHECK_THROWS_AS(case_outcome(f.cases[0], "mode", "1B"), Error);
  CHECK_THROWS_AS(case_outcome(f.cases[0], "flutter_onset_tas", ""), Error);
}

TEST_CASE("EAS without a known density is empty, not TAS", "[io][outcomes]") {
  ResultFile f = outcome_file();
  f.cases[0].conditions = {};
  const auto all_m = outcome_tables(f);
  const OutcomeTable& m = table(all_m, "modes");
  CHECK(num(m, "flutter_onset_tas", 1) == 100);
  CHECK(std::isnan(num(m, "flutter_onset_eas", 1)));
  CHECK(equivalent_airspeed(100, isa(3000.0, UnitSystem::SI).density, UnitSystem::SI) ==
        Approx(100 * std::sqrt(isa(3000.0, UnitSystem::SI).density / 1.225)).epsilon(1e-6));
}

TEST_CASE("the result file stores the tables with units, the reader keeps design tables",
          "[io][outcomes]") {
  const auto dir = temp_dir("outcome_h5");
  const auto path = (dir / "out.h5").string();
  ResultFile f = outcome_file();
  OutcomeTable tasks{"tasks", {{"task", "", TableColumn::Kind::Integer, {0, 1}, {}},
                               {"status", "", TableColumn::Kind::Text, {}, {"done", "done"}}},
                     {{"tasks", "2"}, {"parameter", "fuselage.pitch_inertia"}}};
  f.design_tables = {tasks};
  write_result_file(path, f);
  h5::File h = h5::File::open(path);
  const auto stored = read_outcome_group(h.open_group("study").open_group("outcomes"));
  const auto computed = outcome_tables(f);
  REQUIRE(stored.size() == 4);
  for (std::size_t k = 0; k < computed.size(); ++k) {
    INFO(computed[k].name);
    CHECK(stored[k].name == computed[k].name);
    REQUIRE(stored[k].columns.size() == computed[k].columns.size());
    for (std::size_t c = 0; c < computed[k].columns.size(); ++c) {
      const auto &a = stored[k].columns[c], &b = computed[k].columns[c];
      INFO(b.name);
      CHECK(a.name == b.name);
      CHECK(a.units == b.units);
      CHECK(a.kind == b.kind);
      CHECK(a.texts == b.texts);
      REQUIRE(a.numbers.size() == b.numbers.size());
      for (std::size_t r = 0; r < a.numbers.size(); ++r)
        CHECK((a.numbers[r] == b.numbers[r] || (std::isnan(a.numbers[r]) && std::isnan(b.numbers[r]))));
    }
  }
  const std::string units = h.open_group("study").open_group("outcomes").open_dataset("modes")
                                .read_string_attribute("units");
  CHECK_THAT(units, Catch::Contains("flutter_onset_eas [ft/s]"));
  const ResultFile back = read_result_file(path);
  REQUIRE(back.design_tables.size() == 1);
  CHECK(back.design_tables[0].name == "tasks");
  CHECK(back.design_tables[0].attribute("parameter") == "fuselage.pitch_inertia");
  CHECK(back.cases[0].conditions.density == f.cases[0].conditions.density);
  CHECK(std::isnan(back.cases[1].conditions.density));
}

TEST_CASE("CSV: plain header, shortest numbers, empty for none, quoted texts", "[io][outcomes]") {
  const auto all_m = outcome_tables(outcome_file());
  const OutcomeTable& m = table(all_m, "modes");
  const std::string csv = table_csv(m);
  const std::string header = csv.substr(0, csv.find('\n'));
  CHECK(header.rfind("case_index,case_id,status,unit_system,wing.sweep,label,structural_damping,mode,", 0) == 0);
  CHECK_THAT(csv, Catch::Contains("\n0,a,ok,US,45,\"base, aft\",0.01,1B,18,100,50,0.09,18.5,0,800,400,"));
  CHECK_THAT(csv, Catch::Contains("\n0,a,ok,US,45,\"base, aft\",0.01,2B,60,,,,,,"));
  const auto json = nlohmann::json::parse(table_json(m, "outcomes"));
  CHECK(json["schema"] == "ccflutter-outcomes");
  CHECK(json["rows"][1]["flutter_onset_eas"] == 50.0);
  CHECK(json["rows"][2]["flutter_onset_eas"].is_null());
  CHECK(json["rows"][1]["flutter_onsets"] == 2);
  CHECK(json["columns"][0]["name"] == "case_index");
}

TEST_CASE("filter expressions (--where): comparisons, and or not, missing, errors give the position", "[io][outcomes]") {
  const auto all_m = outcome_tables(outcome_file());
  const OutcomeTable& m = table(all_m, "modes");
  const auto rows = [&](const std::string& e) { return filter_rows(m, e).rows(); };
  CHECK(rows("") == 3);
  CHECK(rows("mode == '1B'") == 1);
  CHECK(rows("mode = \"2B\" or mode == 'SP'") == 2);
  CHECK(rows("required_structural_damping > 0.03 and wing.sweep >= 45") == 1);
  CHECK(rows("not (flutter_onset_tas < 1e+3)") == 1);  // NaN compares false
  CHECK(rows("flutter_onset_tas != 100") == 2);       // ... and != true
  CHECK(rows("missing(flutter_onset_tas)") == 1);
  CHECK(rows("flutter_onset_tas > 50 and flutter_onset_tas < 1000") == 2);
  CHECK(rows("`label` == 'base, aft' and divergence_onset_tas > -5") == 1);
  const auto error_of = [&](const std::string& e) {
    try {
      filter_rows(m, e);
    } catch (const InputError& x) {
      REQUIRE(x.diagnostics().size() == 1);
      CHECK(x.diagnostics()[0].key_path == "--where");
      return x.diagnostics()[0].message;
    }
    FAIL("no error for " << e);
    return std::string();
  };
  CHECK_THAT(error_of("mode == 1B"), Catch::StartsWith("at character 9: "));
  CHECK_THAT(error_of("wing.sweep >> 3"), Catch::StartsWith("at character 13: "));
  CHECK_THAT(error_of("flutter_onset_tass > 3"),
             Catch::StartsWith("at character 1: no column 'flutter_onset_tass'"));
  CHECK_THAT(error_of("mode == '1B' and"), Catch::StartsWith("at character 17: "));
  CHECK_THAT(error_of("(mode == '1B'"), Catch::StartsWith("at character 14: expected ')'"));
  CHECK_THAT(error_of("mode == 'x"), Catch::StartsWith("at character 9: a quoted text is not closed"));
  CHECK_THAT(error_of("3 < 4"), Catch::StartsWith("at character 1: compare a column"));
  CHECK_THAT(error_of("mode > 3"), Catch::Contains("a text compares with"));
}

TEST_CASE("design tables of shards merge by task, completeness from the tasks table",
          "[io][outcomes]") {
  using K = TableColumn::Kind;
  const auto tasks = [](std::vector<double> numbers) {
    return OutcomeTable{"tasks",
                        {{"task", "", K::Integer, numbers, {}},
                         {"status", "", K::Text, {}, std::vector<std::string>(numbers.size(), "done")}},
                        {{"tasks", "3"}}};
  };
  const auto merged = merge_design_tables({{tasks({0, 2})}, {tasks({1})}});
  REQUIRE(merged.size() == 1);
  CHECK(merged[0].columns[0].numbers == std::vector<double>{0, 1, 2});
  CHECK(design_tables_complete(merged));
  CHECK_FALSE(design_tables_complete({tasks({0, 2})}));
  CHECK(design_tables_complete({}));
  OutcomeTable other = tasks({1});
  other.attributes = {{"tasks", "4"}};
  CHECK_THROWS_AS(merge_design_tables({{tasks({0, 2})}, {other}}), InputError);

  // merge_shards: sparse indices, complete when every task is there
  ResultFile a = outcome_file(), b = outcome_file();
  a.cases.resize(1);
  b.cases.erase(b.cases.begin());
  b.cases[0].index = 80;
  a.study_cases = b.study_cases = 0;
  a.design_tables = {tasks({0, 2})};
  b.design_tables = {tasks({1})};
  const ResultFile m = merge_shards({a, b});
  CHECK(m.complete);
  CHECK(m.design_tables[0].rows() == 3);
  b.design_tables = {tasks({})};
  CHECK_FALSE(merge_shards({a, b}).complete);
}
