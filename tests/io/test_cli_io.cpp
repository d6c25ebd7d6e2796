// The summary, compare and merge subcommands: output and exit codes (DESIGN §3).
#include <catch2/catch.hpp>

#include <fstream>

#include <nlohmann/json.hpp>

#include "../test_support.hpp"
#include "ccflutter/io/result_file.hpp"

namespace ccflutter::io::testing {  // tests/io/test_fixture.cpp
ResultFile synthetic_result_file();
void check_same_file(const ResultFile& a, const ResultFile& b);
}  // namespace ccflutter::io::testing

using namespace ccflutter;
using ccflutter::testing::run_cli;
using ccflutter::testing::temp_dir;
using io::testing::synthetic_result_file;

namespace {
std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }
}  // namespace

TEST_CASE("summary prints tables, or JSON with --json, and exits 0", "[io][cli]") {
  const auto dir = temp_dir("io_cli_summary");
  const auto path = dir / "out.h5";
  io::write_result_file(path.string(), synthetic_result_file());
  auto r = run_cli("summary " + quoted(path));
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("case 0 'sweep_m45_base': ok"));
  r = run_cli("summary --json " + quoted(path));
  CHECK(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["schema"] == "ccflutter-summary");
  CHECK(j["cases"].size() == 2);
}

TEST_CASE("summary of a file that is not a result exits 2 with the reason", "[io][cli]") {
  const auto dir = temp_dir("io_cli_bad");
  const auto text = dir / "notes.h5";
  std::ofstream(text) << "just text\n";
  auto r = run_cli("summary " + quoted(text));
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("not an HDF5 file"));
  CHECK(r.out.empty());
  r = run_cli("summary " + quoted(dir / "missing.h5"));
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("no such file"));
}

TEST_CASE("compare exits 0 for equal files and 1 with a report for different ones", "[io][cli]") {
  const auto dir = temp_dir("io_cli_compare");
  const auto a = dir / "a.h5", b = dir / "b.h5";
  io::ResultFile f = synthetic_result_file();
  io::write_result_file(a.string(), f);
  auto r = run_cli("compare " + quoted(a) + " " + quoted(a) + " --rtol 0 --atol 0");
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::EndsWith("equal within rtol=0, atol=0\n"));
  f.cases[0].result.crossings[0].velocity *= 1.01;
  io::write_result_file(b.string(), f);
  r = run_cli("compare " + quoted(a) + " " + quoted(b));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out, Catch::Contains("flutter_onset[0].velocity"));
  CHECK_THAT(r.out, Catch::EndsWith("1 difference\n"));
  r = run_cli("compare " + quoted(a) + " " + quoted(dir / "missing.h5"));
  CHECK(r.exit_code == 2);
  r = run_cli("compare " + quoted(a) + " " + quoted(b) + " --rtol -1");
  CHECK(r.exit_code == 2);
}

TEST_CASE("merge joins shards, exits 0, and refuses to overwrite an input", "[io][cli]") {
  const auto dir = temp_dir("io_cli_merge");
  const io::ResultFile whole = synthetic_result_file();
  io::ResultFile s1 = whole, s2 = whole;
  s1.cases = {whole.cases[0]};
  s2.cases = {whole.cases[1]};
  const auto p1 = dir / "s1.h5", p2 = dir / "s2.h5", out = dir / "merged.h5";
  io::write_result_file(p1.string(), s1);
  io::write_result_file(p2.string(), s2);
  auto r = run_cli("merge " + quoted(out) + " " + quoted(p1) + " " + quoted(p2));
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  io::ResultFile merged = io::read_result_file(out.string());
  CHECK(merged.command_line.rfind("ccflutter merge ", 0) == 0);
  merged.command_line = whole.command_line;  // provenance of the merge itself
  merged.created_utc = whole.created_utc;
  io::testing::check_same_file(whole, merged);
  const auto before = ccflutter::testing::slurp(p1.string());
  r = run_cli("merge " + quoted(p1) + " " + quoted(p1) + " " + quoted(p2));
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("refusing to overwrite"));
  CHECK(ccflutter::testing::slurp(p1.string()) == before);
  r = run_cli("merge " + quoted(dir / "twice.h5") + " " + quoted(p1) + " " + quoted(p1));
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("case index 0"));
}
