// The HDF5 result file and run-cache entries: exact round trip, reproducible bytes, schema
// readable by h5py with units everywhere, atomic writes, corruption detected.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstring>
#include <fstream>
#include <random>
#include <thread>

#include "../test_support.hpp"
#include "ccflutter/io/hdf5.hpp"
#include "ccflutter/io/result_file.hpp"

namespace ccflutter::io::testing {  // tests/io/test_fixture.cpp
ResultFile synthetic_result_file();
double marker_velocity();
void check_same_case(const ResultCase& a, const ResultCase& b);
void check_same_file(const ResultFile& a, const ResultFile& b);
}  // namespace ccflutter::io::testing

using namespace ccflutter;
using namespace ccflutter::io;
using ccflutter::testing::slurp;
using ccflutter::testing::temp_dir;
using ccflutter::testing::write_bytes;
using io::testing::check_same_case;
using io::testing::check_same_file;
using io::testing::synthetic_result_file;
namespace fs = std::filesystem;

namespace {
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> tmp;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos)
      tmp.push_back(e.path().string());
  return tmp;
}
}  // namespace

TEST_CASE("a result file reads back equal field by field, doubles bit for bit", "[io]") {
  const auto dir = temp_dir("io_roundtrip");
  const auto path = (dir / "out.h5").string();
  const ResultFile written = synthetic_result_file();
  write_result_file(path, written);
  const ResultFile read = read_result_file(path);
  check_same_file(written, read);
  // the failed case keeps its group, status and message with empty arrays
  REQUIRE(read.cases.size() == 2);
  CHECK(read.cases[1].result.status == stability::CaseStatus::Failed);
  CHECK(read.cases[1].result.velocity.empty());
  CHECK(read.cases[1].result.eigenvalue.size() == 0);
}

TEST_CASE("cases are stored in index order whatever order they are given in", "[io]") {
  const auto dir = temp_dir("io_order");
  const auto path = (dir / "out.h5").string();
  ResultFile f = synthetic_result_file();
  std::swap(f.cases[0], f.cases[1]);
  write_result_file(path, f);
  const ResultFile read = read_result_file(path);
  REQUIRE(read.cases.size() == 2);
  CHECK(read.cases[0].index == 0);
  CHECK(read.cases[1].index == 1);
  h5::File h = h5::File::open(path);
  CHECK(h.open_group("study").open_dataset("case_id").read_strings() ==
        std::vector<std::string>{"sweep_m45_base", "sweep_0_half"});
}

TEST_CASE(
    "repeated case indices or ids, or parameters off the swept keys, are refused before anything "
    "is written",
    "[io]") {
  const auto dir = temp_dir("io_repeat");
  const auto path = (dir / "out.h5").string();
  ResultFile f = synthetic_result_file();
  f.cases[1].index = 0;
  CHECK_THROWS_WITH(write_result_file(path, f), Catch::Contains("case index 0 repeats"));
  f = synthetic_result_file();
  f.cases[1].id = f.cases[0].id;
  CHECK_THROWS_WITH(write_result_file(path, f), Catch::Contains("repeats"));
  f = synthetic_result_file();
  f.cases[0].parameters.pop_back();
  CHECK_THROWS_WITH(write_result_file(path, f),
                    Catch::Contains("parameters are not the swept keys"));
  CHECK_FALSE(fs::exists(path));
  CHECK(leftovers(dir).empty());
}

TEST_CASE("the same content written twice gives byte-identical files", "[io]") {
  const auto dir = temp_dir("io_bytes");
  const auto a = (dir / "a.h5").string(), b = (dir / "b.h5").string();
  const ResultFile f = synthetic_result_file();  // created_utc fixed
  write_result_file(a, f);
  // HDF5 object times have 1 s resolution: a later second would show if they were written
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  write_result_file(b, f);
  const std::string bytes_a = slurp(a), bytes_b = slurp(b);
  REQUIRE(bytes_a.size() > 1000);
  CHECK(bytes_a.size() == bytes_b.size());
  CHECK(bytes_a == bytes_b);
  // and a different created_utc does change them (the check above can fail)
  ResultFile later = f;
  later.created_utc = "2026-02-01T00:00:00Z";
  write_result_file(b, later);
  CHECK(slurp(b) != bytes_a);
}

TEST_CASE("writes leave no temporary file behind", "[io]") {
  const auto dir = temp_dir("io_tmp");
  const ResultFile f = synthetic_result_file();
  write_result_file((dir / "out.h5").string(), f);
  write_result_file((dir / "out.h5").string(), f);  // replacing an existing file
  write_case_entry((dir / "case.h5").string(), f.cases[0]);
  CHECK(leftovers(dir).empty());
  CHECK(fs::exists(dir / "out.h5"));
  CHECK(fs::exists(dir / "case.h5"));
  // a folder that does not exist: IoError, nothing left
  CHECK_THROWS_AS(write_result_file((dir / "no" / "out.h5").string(), f), IoError);
}

TEST_CASE("h5py reads every dataset, each with a units attribute, velocity is a dimension scale",
          "[io]") {
  if (!fs::exists("/usr/bin/python3") ||
      std::system("/usr/bin/python3 -c 'import h5py' 2>/dev/null") != 0) {
    WARN("skipped: /usr/bin/python3 with h5py not available");
    return;
  }
  const auto dir = temp_dir("io_h5py");
  const auto path = (dir / "out.h5").string();
  write_result_file(path, synthetic_result_file());
  const auto script = dir / "check.py";
  write_bytes(script, R"(import sys, h5py
f = h5py.File(sys.argv[1], 'r')
datasets, missing = [], []
def visit(name, obj):
    if isinstance(obj, h5py.Dataset):
        obj[()]
        datasets.append(name)
        if 'units' not in obj.attrs:
            missing.append(name)
f.visititems(visit)
assert not missing, missing
assert f.attrs['schema'] == 'ccflutter', f.attrs['schema']
assert f.attrs['schema_version'] == '1.0'
assert int(f.attrs['n_cases']) == 2 and int(f.attrs['n_failed']) == 1 and int(f.attrs['complete']) == 1
c = f['cases/sweep_m45_base']
assert c.attrs['status'] == 'ok' and c.attrs['units'] == 'US'
assert c['velocity'].attrs['units'] == 'ft/s'
e = c['eigenvalue']
t = e.id.get_type()  # h5py shows a compound {r, i} as complex128
assert t.get_nmembers() == 2 and t.get_member_name(0) == b'r' and t.get_member_name(1) == b'i'
assert e.shape == (4, 3)
assert abs(e[1, 2] - complex(-0.25, 24.25)) < 1e-12, e[1, 2]
assert c['damping'].dims[0][0].name == '/cases/sweep_m45_base/velocity'
x = c['crossings']
assert list(x.dtype.names) == ['mode', 'kind', 'velocity', 'frequency', 'mach', 'damping_threshold', 'at_sweep_start']
assert x['kind'][0].decode() == 'flutter_onset' and x['at_sweep_start'][0] == 1 and x['at_sweep_start'][1] == 0
assert list(f['cases/sweep_m45_base/min_damping'].dtype.names) == ['mode', 'damping', 'velocity', 'required_structural_damping']
assert list(f['study/wing.sweep'][()]) == [-45.0, 0.0]
assert [s.decode() for s in f['study/label'][()]] == ['base', 'half']
assert f['cases/sweep_0_half/damping'].shape == (0, 0)
assert f['cases/sweep_0_half/velocity'].attrs['units'] == 'm/s'
print(len(datasets))
)");
  const std::string out = (dir / "out.txt").string();
  const std::string cmd =
      "/usr/bin/python3 '" + script.string() + "' '" + path + "' >'" + out + "' 2>&1";
  const int status = std::system(cmd.c_str());
  INFO(slurp(out));
  REQUIRE(status == 0);
  // /study: 3 + 2 parameters + 3 outcome tables (modes, cases, events); /provenance: 1; per case 13
  CHECK(std::stoi(slurp(out)) == 35);
}

TEST_CASE("a truncated file, random bytes and foreign HDF5 files give ResultFileError", "[io]") {
  const auto dir = temp_dir("io_bad");
  const auto good = (dir / "good.h5").string();
  write_result_file(good, synthetic_result_file());
  const std::string bytes = slurp(good);

  const auto truncated = dir / "truncated.h5";
  write_bytes(truncated, bytes.substr(0, bytes.size() / 2));
  CHECK_THROWS_AS(read_result_file(truncated.string()), ResultFileError);

  std::mt19937 rng(7);
  std::string noise(8192, '\0');
  for (char& ch : noise) ch = static_cast<char>(rng() & 0xff);
  write_bytes(dir / "noise.h5", noise);
  CHECK_THROWS_WITH(read_result_file((dir / "noise.h5").string()),
                    Catch::Contains("not an HDF5 file"));

  CHECK_THROWS_WITH(read_result_file((dir / "missing.h5").string()),
                    Catch::Contains("no such file"));

  {
    h5::File foreign = h5::File::create((dir / "foreign.h5").string());
    foreign.write_attribute("title", "someone else's data");
    foreign.close();
  }
  CHECK_THROWS_WITH(read_result_file((dir / "foreign.h5").string()),
                    Catch::Contains("not a ccflutter file"));

  {
    h5::File future = h5::File::create((dir / "future.h5").string());
    future.write_attribute("schema", "ccflutter");
    future.write_attribute("schema_version", "2.0");
    future.close();
  }
  CHECK_THROWS_WITH(
      read_result_file((dir / "future.h5").string()),
      Catch::Contains("schema_version '2.0' is not supported") && Catch::Contains("reads 1.x"));

  for (const char* schema : {"ccflutter", "ccflutter-case"}) {
    h5::File past = h5::File::create((dir / "past.h5").string());
    past.write_attribute("schema", schema);
    past.write_attribute("schema_version", "0.9");
    past.close();
    std::string message;
    try {
      if (std::string(schema) == "ccflutter") read_result_file((dir / "past.h5").string());
      else read_case_entry((dir / "past.h5").string());
    } catch (const ResultFileError& e) {
      message = e.what();
    }
    INFO(schema);
    if (std::string(schema) == "ccflutter")
      CHECK_THAT(message, Catch::Contains("past.h5") &&
                              Catch::Contains("schema_version '0.9' is not supported") &&
                              Catch::Contains("reads 1.x"));
    else  // a case entry must carry the seal this build writes; libhdf5 never parses it otherwise
      CHECK_THAT(message, Catch::Contains("past.h5: not a sealed ccflutter file"));
  }

  write_case_entry((dir / "entry.h5").string(), synthetic_result_file().cases[0]);
  CHECK_THROWS_WITH(read_result_file((dir / "entry.h5").string()),
                    Catch::Contains("run-cache case entry"));
}

TEST_CASE("a case entry reads back equal, checksum verified", "[io]") {
  const auto dir = temp_dir("io_entry");
  const ResultFile f = synthetic_result_file();
  for (const auto& c : f.cases) {
    const auto path = (dir / (c.id + ".h5")).string();
    write_case_entry(path, c);
    check_same_case(c, read_case_entry(path));
  }
  CHECK_THROWS_WITH(read_case_entry((dir / "nothing.h5").string()),
                    Catch::Contains("no such file"));
}

TEST_CASE("a flipped byte in a case entry's data is detected by its checksum", "[io]") {
  const auto dir = temp_dir("io_flip");
  const auto path = dir / "entry.h5";
  write_case_entry(path.string(), synthetic_result_file().cases[0]);
  std::string bytes = slurp(path.string());
  const double marker = io::testing::marker_velocity();
  std::string pattern(sizeof marker, '\0');
  std::memcpy(pattern.data(), &marker, sizeof marker);  // little-endian, as stored
  const auto at = bytes.find(pattern);
  REQUIRE(at != std::string::npos);
  REQUIRE(bytes.find(pattern, at + 1) == std::string::npos);  // the velocity dataset only
  bytes[at + 3] = static_cast<char>(bytes[at + 3] ^ 0x10);    // a mantissa bit
  write_bytes(path, bytes);
  CHECK_THROWS_AS(read_case_entry(path.string()), ResultFileError);
  CHECK_THROWS_WITH(read_case_entry(path.string()), Catch::Contains("checksum"));
  // a truncated entry is refused too
  write_bytes(path, bytes.substr(0, bytes.size() - 100));
  CHECK_THROWS_AS(read_case_entry(path.string()), ResultFileError);
}

TEST_CASE("plain numbers are told from other YAML scalars", "[io]") {
  CHECK(plain_number("45") == 45.0);
  CHECK(plain_number("-1.5e+3") == -1500.0);
  CHECK(plain_number(".5") == 0.5);
  CHECK(plain_number("0.0") == 0.0);
  for (const char* s : {"base", "true", ".inf", "0x10", "", "1_000", " 4", "4 ", "nan", "1e"})
    CHECK_FALSE(plain_number(s).has_value());
}
