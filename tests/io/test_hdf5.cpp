// The RAII HDF5 layer: move-only handles, values of every kind round-trip, errors name the
// file and the object.
#include <catch2/catch.hpp>

#include <type_traits>

#include "../test_support.hpp"
#include "ccflutter/core/error.hpp"
#include "ccflutter/io/hdf5.hpp"

using namespace ccflutter;
using namespace ccflutter::io;
using ccflutter::testing::temp_dir;

static_assert(!std::is_copy_constructible_v<h5::Handle> && !std::is_copy_assignable_v<h5::Handle>);
static_assert(std::is_nothrow_move_constructible_v<h5::Handle> &&
              std::is_nothrow_move_assignable_v<h5::Handle>);
static_assert(!std::is_copy_constructible_v<h5::File> && std::is_move_constructible_v<h5::File>);

TEST_CASE("a moved-from handle is empty and the moved-to one owns the identifier", "[io]") {
  h5::Handle a(H5Screate(H5S_SCALAR));
  REQUIRE(a);
  const hid_t id = a.get();
  h5::Handle b(std::move(a));
  CHECK_FALSE(a);
  CHECK(b.get() == id);
  CHECK(H5Iis_valid(id) > 0);
  b.reset();
  CHECK(H5Iis_valid(id) <= 0);  // closed
}

TEST_CASE("values of every kind read back as written", "[io]") {
  const auto dir = temp_dir("io_h5_values");
  const auto path = (dir / "v.h5").string();
  {
    h5::File f = h5::File::create(path);
    h5::Group g = f.create_group("g");
    g.write_attribute("name", "ζ café");
    g.write_attribute("count", 42);
    g.write_attribute("big", 1LL << 40);
    g.write_attribute("ratio", 0.1);
    g.write_attribute("list", std::vector<std::string>{"a", "", "bc"});
    g.write_attribute("none", std::vector<std::string>{});
    g.write_doubles("m", {1, 2, 3, 4, 5, 6}, {2, 3});
    g.write_ints("i", {-7, 0, 7});
    g.write_int8s("b", {-1, 0, 1});
    g.write_complex("z", {{1.5, -2.5}, {0.0, 1e-300}});
    g.write_strings("fixed", {"SP", "", "1B"}, h5::StringStorage::Fixed);
    g.write_strings("variable", {"SP", "", "ζ"}, h5::StringStorage::Variable);
    g.write_string("empty", "");
    g.write_doubles("nothing", {}, {0, 3});
    g.write_table("t",
                  {h5::Column::of_strings("s", {"x", "yy"}),
                   h5::Column::of_doubles("d", {1.25, -2}), h5::Column::of_int8s("f", {1, 0})},
                  h5::StringStorage::Variable);
    g.write_table("t0", {h5::Column::of_strings("s", {}), h5::Column::of_doubles("d", {})});
    f.close();
  }
  h5::File f = h5::File::open(path);
  h5::Group g = f.open_group("g");
  CHECK(g.read_string_attribute("name") == "ζ café");
  CHECK(g.read_int_attribute("count") == 42);
  CHECK(g.read_int_attribute("big") == (1LL << 40));
  CHECK(g.read_double_attribute("ratio") == 0.1);
  CHECK(g.read_strings_attribute("list") == std::vector<std::string>{"a", "", "bc"});
  CHECK(g.read_strings_attribute("none").empty());
  CHECK(g.open_dataset("m").shape() == std::vector<hsize_t>{2, 3});
  CHECK(g.open_dataset("m").read_doubles() == std::vector<double>{1, 2, 3, 4, 5, 6});
  CHECK(g.open_dataset("i").read_ints() == std::vector<int>{-7, 0, 7});
  CHECK(g.open_dataset("b").read_int8s() == std::vector<std::int8_t>{-1, 0, 1});
  CHECK(g.open_dataset("z").read_complex() ==
        std::vector<std::complex<double>>{{1.5, -2.5}, {0.0, 1e-300}});
  CHECK(g.open_dataset("fixed").read_strings() == std::vector<std::string>{"SP", "", "1B"});
  CHECK(g.open_dataset("variable").read_strings() == std::vector<std::string>{"SP", "", "ζ"});
  CHECK(g.open_dataset("empty").read_string().empty());
  CHECK(g.open_dataset("nothing").shape() == std::vector<hsize_t>{0, 3});
  CHECK(g.open_dataset("nothing").read_doubles().empty());
  const h5::Table t = g.open_dataset("t").read_table();
  REQUIRE(t.size() == 3);
  CHECK(t[0].name == "s");
  CHECK(t[0].strings == std::vector<std::string>{"x", "yy"});
  CHECK(t[1].doubles == std::vector<double>{1.25, -2});
  CHECK(t[2].kind == h5::Column::Kind::Int8);
  CHECK(t[2].int8s == std::vector<std::int8_t>{1, 0});
  const h5::Table t0 = g.open_dataset("t0").read_table();
  REQUIRE(t0.size() == 2);
  CHECK(t0[0].strings.empty());
  CHECK(g.member_names() == std::vector<std::string>{"b", "empty", "fixed", "i", "m", "nothing",
                                                     "t", "t0", "variable", "z"});
}

TEST_CASE("HDF5 failures throw IoError naming the file and the object", "[io]") {
  const auto dir = temp_dir("io_h5_errors");
  const auto path = (dir / "e.h5").string();
  {
    h5::File f = h5::File::create(path);
    h5::Group g = f.create_group("grp");
    g.write_strings("labels", {"a"});
    CHECK_THROWS_WITH(g.create_group("labels"),
                      Catch::Contains(path) && Catch::Contains("/grp") &&
                          Catch::Contains("cannot create group 'labels'"));
    CHECK_THROWS_WITH(g.write_doubles("m", {1, 2, 3}, {2, 2}),
                      Catch::Contains("do not fill its shape"));
    f.close();
  }
  h5::File f = h5::File::open(path);
  h5::Group g = f.open_group("grp");
  CHECK_THROWS_WITH(g.open_dataset("nope"),
                    Catch::Contains(path + ": /grp: missing dataset 'nope'"));
  CHECK_THROWS_WITH(g.open_dataset("labels").read_doubles(),
                    Catch::Contains("/grp/labels: cannot read"));
  CHECK_THROWS_WITH(g.open_dataset("labels").read_complex(),
                    Catch::Contains("not a complex compound"));
  CHECK_THROWS_WITH(g.read_int_attribute("count"), Catch::Contains("missing attribute 'count'"));
  CHECK_THROWS_AS(h5::File::create((dir / "no" / "x.h5").string()), IoError);
  CHECK_FALSE(h5::is_hdf5((dir / "no" / "x.h5").string()));
  CHECK(h5::is_hdf5(path));
}
