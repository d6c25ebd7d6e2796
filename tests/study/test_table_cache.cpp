// The parsed-table cache (issue 14, "start fast"; docs/CONFIG.md): a valid airfoil table is kept
// parsed under the SHA-256 of its YAML and loads identically from there; anything damaged under
// that name is ignored and rewritten; invalid tables are never cached (their errors always come
// from the YAML, located).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>

#include "../test_support.hpp"
#include "ccflutter/aero/airfoil_table.hpp"
#include "ccflutter/study/config.hpp"
#include "study_test_support.hpp"

using namespace ccflutter;
using namespace ccflutter::study;
namespace fs = std::filesystem;

namespace {

/// CCFLUTTER_TABLE_CACHE set to a fresh folder for the scope.
struct TableCacheFolder {
  fs::path dir;
  explicit TableCacheFolder(const std::string& name) : dir(ccflutter::testing::temp_dir(name)) {
    ::setenv("CCFLUTTER_TABLE_CACHE", dir.c_str(), 1);
  }
  ~TableCacheFolder() {
    ::unsetenv("CCFLUTTER_TABLE_CACHE");
    fs::remove_all(dir);
  }
  std::vector<fs::path> files() const {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
    return out;
  }
};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void check_identical(const aero::AirfoilTable& a, const aero::AirfoilTable& b) {
  CHECK(a.name == b.name);
  CHECK(a.description == b.description);
  CHECK(a.source == b.source);
  CHECK(a.interpolation == b.interpolation);
  CHECK(a.extrapolation == b.extrapolation);
  CHECK(same_bits(a.alpha, b.alpha));
  CHECK(same_bits(a.mach, b.mach));
  CHECK(same_bits(a.cmu, b.cmu));
  CHECK(same_bits(a.lift_slope, b.lift_slope));
  CHECK(same_bits(a.moment_slope, b.moment_slope));
}

std::shared_ptr<const aero::AirfoilTable> load(const std::string& path, std::string* problems = nullptr) {
  InputCache cache;
  Diagnostics d;
  auto t = cache.airfoil_table(path, d);
  if (problems)
    for (const auto& p : d.list()) *problems += p.str() + "\n";
  return t;
}

const std::string kTable = ccflutter::testing::repo_file("configs/airfoils/cc17_representative.yaml");

}  // namespace

TEST_CASE("a table loads identically from the YAML and from the parsed-table cache",
          "[study][table_cache]") {
  std::shared_ptr<const aero::AirfoilTable> from_yaml;
  {
    ::setenv("CCFLUTTER_TABLE_CACHE", "", 1);  // "" switches the cache off
    from_yaml = load(kTable);
    ::unsetenv("CCFLUTTER_TABLE_CACHE");
  }
  REQUIRE(from_yaml);
  const TableCacheFolder folder("table_cache_same");
  const auto first = load(kTable);  // parses the YAML, stores the table
  REQUIRE(first);
  REQUIRE(folder.files().size() == 1);
  const auto second = load(kTable);  // from the cache
  REQUIRE(second);
  check_identical(*from_yaml, *first);
  check_identical(*from_yaml, *second);
  CHECK(aero::lookup(*second, 0.31, 0.0123, 4.0).lift_slope ==
        aero::lookup(*from_yaml, 0.31, 0.0123, 4.0).lift_slope);
}

TEST_CASE("a damaged parsed-table cache file is ignored and rewritten", "[study][table_cache]") {
  const TableCacheFolder folder("table_cache_damage");
  const auto reference = load(kTable);
  REQUIRE(reference);
  const fs::path file = folder.files().at(0);
  const std::string bytes = ccflutter::testing::slurp(file.string());
  const std::string damaged[] = {
      "",
      bytes.substr(0, bytes.size() / 2),
      bytes.substr(0, bytes.size() - 1),
      bytes + "x",
      [&] {
        std::string b = bytes;
        b[b.size() / 3] ^= 0x20;
        return b;
      }(),
      std::string(bytes.size(), '\0'),
  };
  for (const auto& d : damaged) {
    ccflutter::testing::write_bytes(file, d);
    const auto t = load(kTable);
    REQUIRE(t);
    check_identical(*reference, *t);
    CHECK(ccflutter::testing::slurp(file.string()) == bytes);  // rewritten
  }
}

TEST_CASE("an invalid table is never cached: its errors are located in the YAML every time",
          "[study][table_cache]") {
  const TableCacheFolder folder("table_cache_invalid");
  const std::string bad =
      ccflutter::testing::repo_file("tests/data/hostile/airfoils/nonmonotone.yaml");
  REQUIRE(fs::exists(bad));
  for (int k = 0; k < 2; ++k) {
    std::string problems;
    CHECK_FALSE(load(bad, &problems));
    CHECK_THAT(problems, Catch::Contains(bad + ":"));
  }
  CHECK(folder.files().empty());
}

TEST_CASE("decode_table takes only what encode_table wrote", "[study][table_cache]") {
  const auto t = load(kTable);
  REQUIRE(t);
  const std::string bytes = aero::encode_table(*t);
  const auto back = aero::decode_table(bytes);
  REQUIRE(back);
  check_identical(*t, *back);
  // every truncation, and a byte flipped in the header or the first length, is refused
  for (std::size_t n = 0; n < bytes.size(); n += 1 + n / 8) CHECK_FALSE(aero::decode_table(bytes.substr(0, n)));
  for (std::size_t at : {std::size_t{0}, std::size_t{24}, std::size_t{32}, std::size_t{33}}) {
    std::string b = bytes;
    b[at] ^= 0x7f;
    CHECK_FALSE(aero::decode_table(b));
  }
  CHECK_FALSE(aero::decode_table(bytes + "trailing"));
}
