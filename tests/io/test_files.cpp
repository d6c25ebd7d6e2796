// io/files: checked atomic writes, temporaries a signal handler can remove, reads that never
// block or over-read, output paths checked by identity; the in-memory HDF5 images and the seal.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "../test_support.hpp"
#include "ccflutter/core/error.hpp"
#include "ccflutter/io/files.hpp"
#include "ccflutter/io/hdf5.hpp"
#include "ccflutter/io/result_file.hpp"

namespace ccflutter::io::testing {  // tests/io/test_fixture.cpp
ResultFile synthetic_result_file();
}  // namespace ccflutter::io::testing

using namespace ccflutter;
using namespace ccflutter::io;
using ccflutter::testing::slurp;
using ccflutter::testing::temp_dir;
using ccflutter::testing::write_bytes;
namespace fs = std::filesystem;

TEST_CASE("an atomic write replaces the file whole, a failure names the file and leaves nothing",
          "[io][files]") {
  const auto dir = temp_dir("io_files_atomic");
  const std::string path = (dir / "a.txt").string();
  write_file_atomically(path, "first");
  write_file_atomically(path, "second, longer");
  CHECK(slurp(path) == "second, longer");
  CHECK_FALSE(fs::exists(temporary_name(path)));
  const std::string missing = (dir / "no/such/folder/a.txt").string();
  CHECK_THROWS_WITH(write_file_atomically(missing, "x"),
                    Catch::Contains("cannot write '" + missing + "': No such file or directory"));
  fs::create_directories(dir / "folder");
  CHECK_THROWS_WITH(write_file_atomically((dir / "folder").string(), "x"),
                    Catch::Contains("cannot rename") && Catch::Contains("Is a directory"));
  CHECK_FALSE(fs::exists(temporary_name((dir / "folder").string())));
  fs::remove_all(dir);
}

TEST_CASE("registered temporaries are removed by remove_temporaries_in_progress", "[io][files]") {
  const auto dir = temp_dir("io_files_temporaries");
  const std::string a = (dir / "a.tmp.1").string(), b = (dir / "b.tmp.1").string();
  {
    Temporary ta(a), tb(b);
    write_bytes(a, "partial");
    write_bytes(b, "partial");
    tb.commit();  // renamed away in real use: no longer ours
    remove_temporaries_in_progress();
    CHECK_FALSE(fs::exists(a));
    CHECK(fs::exists(b));
  }
  CHECK(fs::exists(b));  // committed: the destructor leaves it
  {
    Temporary t(a);
    write_bytes(a, "partial");
  }
  CHECK_FALSE(fs::exists(a));  // not committed: the destructor removes it
  fs::remove_all(dir);
}

TEST_CASE("ReadableFile refuses what is not a regular file without blocking, and bounds reads",
          "[io][files]") {
  const auto dir = temp_dir("io_files_read");
  REQUIRE(::mkfifo((dir / "fifo").c_str(), 0644) == 0);  // no writer: opening must not wait
  CHECK_THROWS_WITH(ReadableFile((dir / "fifo").string()), Catch::Contains("it is a FIFO, not a regular file"));
  CHECK_THROWS_WITH(ReadableFile(dir.string()), Catch::Contains("it is a directory"));
  CHECK_THROWS_WITH(ReadableFile("/dev/zero"), Catch::Contains("it is a device"));
  CHECK_THROWS_WITH(ReadableFile((dir / "none").string()), Catch::Contains("No such file"));
  write_bytes(dir / "f", "0123456789");
  const ReadableFile f((dir / "f").string());
  CHECK(f.size() == 10);
  CHECK(f.read_all(10) == "0123456789");
  CHECK_THROWS_WITH(f.read_all(9), Catch::Contains("is 10 bytes, more than the 9"));
  char buffer[4];
  f.read_at(6, buffer, 4);
  CHECK(std::string(buffer, 4) == "6789");
  CHECK_THROWS_WITH(f.read_at(8, buffer, 4), Catch::Contains("ended early"));
  fs::remove_all(dir);
}

TEST_CASE("check_output_path knows an input under any name and refuses non-regular files",
          "[io][files]") {
  const auto dir = temp_dir("io_files_outputs");
  const std::string input = (dir / "in.yaml").string();
  write_bytes(input, "units: US\n");
  fs::create_hard_link(input, dir / "hard.yaml");
  fs::create_symlink(input, dir / "soft.yaml");
  const std::vector<std::string> inputs = {input};
  for (const std::string& name : {input, (dir / "hard.yaml").string(), (dir / "soft.yaml").string(),
                                  (dir / "." / "in.yaml").string()}) {
    INFO(name);
    CHECK_THROWS_AS(check_output_path(name, "result file", "-o", inputs, true), InputError);
  }
  CHECK_THROWS_WITH(check_output_path(dir.string(), "result file", "-o", inputs, true),
                    Catch::Contains("it is a directory"));
  CHECK_THROWS_WITH(check_output_path("/dev/null", "depfile", "--depfile", inputs, true),
                    Catch::Contains("'/dev/null': it is a device"));
  CHECK_NOTHROW(check_output_path((dir / "new/out.h5").string(), "result file", "-o", inputs, true));
  CHECK(fs::is_directory(dir / "new"));  // the folder is made (and probed) before computing
  CHECK(fs::is_empty(dir / "new"));      // the probe is gone
  CHECK_NOTHROW(check_output_path((dir / "other/out.h5").string(), "result file", "-o", inputs, false));
  CHECK_FALSE(fs::exists(dir / "other"));  // a dry run only looks
  const std::string under_file = input + "/out.h5";
  CHECK_THROWS_WITH(check_output_path(under_file, "result file", "-o", inputs, true),
                    Catch::Contains("Not a directory"));
  fs::remove_all(dir);
}

TEST_CASE("an in-memory HDF5 image opens like the file, also two at once under one name",
          "[io][files]") {
  std::string images[2];
  for (int k = 0; k < 2; ++k) {
    h5::File f = h5::File::create_in_memory("mem.h5", 512);
    f.write_attribute("k", k);
    f.create_group("g").write_doubles("x", {1.5, -2.5 * k});
    images[k] = f.close_to_image();
  }
  const std::string block(512, '\0');  // the user block the image leaves room for
  h5::File a = h5::File::open_image("mem.h5", block + images[0]);
  h5::File b = h5::File::open_image("mem.h5", block + images[1]);
  CHECK(a.read_int_attribute("k") == 0);
  CHECK(b.read_int_attribute("k") == 1);
  CHECK(b.open_group("g").open_dataset("x").read_doubles() == std::vector<double>{1.5, -2.5});
  CHECK(images[0].size() == images[1].size());  // reproducible layout
  CHECK_THROWS_WITH(h5::File::open_image("junk.h5", std::string(4096, 'x')),
                    Catch::Contains("junk.h5"));
}

TEST_CASE("the seal records the size, and a file sealed before the size was recorded still reads",
          "[io][files]") {
  const auto dir = temp_dir("io_files_seal");
  const std::string path = (dir / "r.h5").string();
  write_result_file(path, io::testing::synthetic_result_file());
  std::string bytes = slurp(path);
  REQUIRE(bytes.rfind("ccflutter-sha256:", 0) == 0);
  const std::string size_line = "\nsize:" + std::to_string(bytes.size()) + "\n";
  const auto at = bytes.find(size_line);
  REQUIRE(at == 17 + 64);
  // the first seals: the digest line only
  std::memset(bytes.data() + at + 1, 0, size_line.size() - 1);
  write_bytes(path, bytes);
  CHECK(read_result_file(path).cases.size() == io::testing::synthetic_result_file().cases.size());
  // one byte more or less: refused by its size before anything else is read
  write_result_file(path, io::testing::synthetic_result_file());
  bytes = slurp(path);
  write_bytes(path, bytes + "x");
  CHECK_THROWS_WITH(read_result_file(path),
                    Catch::Contains(std::to_string(bytes.size() + 1) + " bytes, its seal says " +
                                    std::to_string(bytes.size())));
  fs::remove_all(dir);
}
