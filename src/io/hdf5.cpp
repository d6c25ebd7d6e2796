#include "ccflutter/io/hdf5.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <numeric>
#include <utility>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"

#include <H5DSpublic.h>

namespace ccflutter::io::h5 {

namespace {

#if defined(__SANITIZE_ADDRESS__)
#define CCFLUTTER_LEAK_CHECKED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CCFLUTTER_LEAK_CHECKED 1
#endif
#endif

// Start-up (issue 14): HDF5 shuts itself down at exit (H5close: every free list, type and
// property class freed, 2 % of a one-case run). Nothing is left open by then (files are written
// through in-memory images and closed by their handles), so the process just ends. Under
// AddressSanitizer it still shuts down, for the leak check. Effective before HDF5's first call.
void skip_shutdown_at_exit() {
#ifndef CCFLUTTER_LEAK_CHECKED
  static const bool once = [] { return H5dont_atexit() >= 0; }();
  (void)once;
#endif
}

// HDF5's error stack is per thread in the thread-safe build, and so is its automatic printing.
void silence_hdf5() {
  thread_local bool silenced = false;
  if (!silenced) {
    skip_shutdown_at_exit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    silenced = true;
  }
}

herr_t collect_error(unsigned, const H5E_error2_t* err, void* data) {
  auto* messages = static_cast<std::vector<std::string>*>(data);
  if (err->desc && *err->desc) messages->emplace_back(err->desc);
  return 0;
}

// The innermost (most specific) and outermost messages of HDF5's error stack, then clear it.
std::string hdf5_message() {
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_error, &messages);
  H5Eclear2(H5E_DEFAULT);
  if (messages.empty()) return "";
  if (messages.size() == 1 || messages.front() == messages.back()) return ": " + messages.front();
  return ": " + messages.back() + " (" + messages.front() + ")";
}

[[noreturn]] void fail_file(const std::string& file, const std::string& what) {
  throw IoError(fmt::format("{}: {}{}", file, what, hdf5_message()));
}

Handle make_plist(hid_t cls) {
  Handle p(H5Pcreate(cls));
  if (!p) throw IoError("HDF5: cannot create a property list" + hdf5_message());
  return p;
}

// Object creation without modification times: identical content gives identical bytes.
// A group's links stay in its object header up to kCompactMembers: with HDF5's default of 8, a
// case group (13 datasets) got a fractal heap and a B-tree of its own (the result file of 2000
// cases is a fifth smaller without them). /cases, with a link per case, still goes dense.
// (Attributes keep HDF5's default: compact storage of a case's 20 measured no faster.)
constexpr unsigned kCompactMembers = 32;
Handle untimed_plist(hid_t cls) {
  Handle p = make_plist(cls);
  if (H5Pset_obj_track_times(p.get(), 0) < 0)
    throw IoError("HDF5: cannot switch off object times" + hdf5_message());
  if (cls != H5P_DATASET_CREATE &&
      H5Pset_link_phase_change(p.get(), kCompactMembers, kCompactMembers * 3 / 4) < 0)
    throw IoError("HDF5: cannot set the link storage" + hdf5_message());
  return p;
}

Handle utf8_link_plist() {
  Handle p = make_plist(H5P_LINK_CREATE);
  H5Pset_char_encoding(p.get(), H5T_CSET_UTF8);
  return p;
}

Handle simple_space(const std::vector<hsize_t>& shape) {
  if (shape.empty()) return Handle(H5Screate(H5S_SCALAR));
  return Handle(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr));
}

// A UTF-8 string type: variable length, or fixed of `size` bytes (>= 1) padded with NULs.
Handle string_type(StringStorage storage, std::size_t size) {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(),
              storage == StringStorage::Variable ? H5T_VARIABLE : std::max<std::size_t>(size, 1));
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  if (storage == StringStorage::Fixed) H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
  return t;
}

std::size_t longest(const std::vector<std::string>& values) {
  std::size_t n = 0;
  for (const auto& v : values) n = std::max(n, v.size());
  return n;
}

// Fixed-length text buffer: each value NUL-padded to `size` bytes.
std::vector<char> pack_fixed(const std::vector<std::string>& values, std::size_t size) {
  std::vector<char> buffer(values.size() * size, '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    std::memcpy(buffer.data() + i * size, values[i].data(), values[i].size());
  return buffer;
}

std::vector<const char*> pointers(const std::vector<std::string>& values) {
  std::vector<const char*> p;
  for (const auto& v : values) p.push_back(v.c_str());
  return p;
}

using Reader = std::function<herr_t(hid_t mem_type, void* buffer)>;

// Read n strings of a string `file_type` (fixed or variable length) through `read`.
std::vector<std::string> read_text(hid_t file_type, std::size_t n, const Reader& read,
                                   const std::function<void(const std::string&)>& fail) {
  if (H5Tget_class(file_type) != H5T_STRING) fail("not a string");
  const H5T_cset_t cset = H5Tget_cset(file_type);
  std::vector<std::string> out;
  out.reserve(n);
  if (H5Tis_variable_str(file_type) > 0) {
    Handle mem = string_type(StringStorage::Variable, 0);
    H5Tset_cset(mem.get(), cset);
    std::vector<char*> p(n, nullptr);
    if (n > 0 && read(mem.get(), p.data()) < 0) fail("cannot read strings");
    for (char* s : p) {
      out.emplace_back(s ? s : "");
      H5free_memory(s);
    }
    return out;
  }
  const std::size_t size = H5Tget_size(file_type);
  Handle mem = string_type(StringStorage::Fixed, size);
  H5Tset_cset(mem.get(), cset);
  std::vector<char> buffer(n * size);
  if (n > 0 && read(mem.get(), buffer.data()) < 0) fail("cannot read strings");
  for (std::size_t i = 0; i < n; ++i) {
    const char* s = buffer.data() + i * size;
    out.emplace_back(s, strnlen(s, size));
  }
  return out;
}

Handle complex_type(hid_t member) {
  Handle t(H5Tcreate(H5T_COMPOUND, 2 * sizeof(double)));
  H5Tinsert(t.get(), "r", 0, member);
  H5Tinsert(t.get(), "i", sizeof(double), member);
  return t;
}

// Property lists used for every object, made once and never closed (HDF5 closes them when it
// shuts down): making them per object was a good part of the cost of writing thousands of small
// datasets. Thread-safe initialisation; HDF5 itself is used by one thread at a time.
hid_t shared_plist(Handle (*make)()) {
  Handle p = make();
  return p.release();
}
hid_t group_create_plist() {
  static const hid_t p = shared_plist([] { return untimed_plist(H5P_GROUP_CREATE); });
  return p;
}
hid_t dataset_create_plist() {
  static const hid_t p = shared_plist([] { return untimed_plist(H5P_DATASET_CREATE); });
  return p;
}
// Datasets of up to kCompactBytes are stored in their object header (compact layout): no separate
// raw-data block to allocate and write, and one read of the header gets the values.
constexpr std::size_t kCompactBytes = 16 << 10;
hid_t compact_dataset_create_plist() {
  static const hid_t p = shared_plist([] {
    Handle d = untimed_plist(H5P_DATASET_CREATE);
    if (H5Pset_layout(d.get(), H5D_COMPACT) < 0)
      throw IoError("HDF5: cannot select the compact layout" + hdf5_message());
    return d;
  });
  return p;
}
hid_t link_create_plist() {
  static const hid_t p = shared_plist(utf8_link_plist);
  return p;
}
// Type conversion buffers of 64 KiB (HDF5 converts in strips of that size): its default
// allocates and zeroes 1 MiB, twice for compound types, on every read or write that converts,
// which was most of the cost of reading a cache entry.
hid_t transfer_plist() {
  static const hid_t p = shared_plist([] {
    Handle x = make_plist(H5P_DATASET_XFER);
    if (H5Pset_buffer(x.get(), std::size_t{1} << 16, nullptr, nullptr) < 0)
      throw IoError("HDF5: cannot size the conversion buffer" + hdf5_message());
    return x;
  });
  return p;
}

// A scalar dataspace and the variable-length UTF-8 string type of every string attribute, made
// once like the property lists above (a result file has some 40 attributes per case).
hid_t scalar_space() {
  static const hid_t s = [] {
    Handle h(H5Screate(H5S_SCALAR));
    if (!h) throw IoError("HDF5: cannot create a scalar dataspace" + hdf5_message());
    return h.release();
  }();
  return s;
}
hid_t variable_string_type() {
  static const hid_t t = [] {
    Handle h = string_type(StringStorage::Variable, 0);
    if (!h) throw IoError("HDF5: cannot create a string type" + hdf5_message());
    return h.release();
  }();
  return t;
}

std::size_t product(const std::vector<hsize_t>& shape) {
  return std::accumulate(shape.begin(), shape.end(), std::size_t{1},
                         [](std::size_t a, hsize_t b) { return a * static_cast<std::size_t>(b); });
}

}  // namespace

// ---------------------------------------------------------------------------------- Handle

Handle::Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    reset();
    id_ = std::exchange(other.id_, H5I_INVALID_HID);
  }
  return *this;
}

hid_t Handle::release() noexcept { return std::exchange(id_, H5I_INVALID_HID); }

void Handle::reset() noexcept {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE:
      H5Fclose(id_);
      break;
    case H5I_GROUP:
      H5Gclose(id_);
      break;
    case H5I_DATATYPE:
      H5Tclose(id_);
      break;
    case H5I_DATASPACE:
      H5Sclose(id_);
      break;
    case H5I_DATASET:
      H5Dclose(id_);
      break;
    case H5I_ATTR:
      H5Aclose(id_);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(id_);
      break;
    default:
      break;  // already closed (a file closed with H5F_CLOSE_STRONG takes its objects)
  }
  id_ = H5I_INVALID_HID;
}

// ---------------------------------------------------------------------------------- Column

Column Column::of_strings(std::string name, std::vector<std::string> values) {
  Column c;
  c.name = std::move(name);
  c.kind = Kind::String;
  c.strings = std::move(values);
  return c;
}

Column Column::of_doubles(std::string name, std::vector<double> values) {
  Column c;
  c.name = std::move(name);
  c.kind = Kind::Double;
  c.doubles = std::move(values);
  return c;
}

Column Column::of_int8s(std::string name, std::vector<std::int8_t> values) {
  Column c;
  c.name = std::move(name);
  c.kind = Kind::Int8;
  c.int8s = std::move(values);
  return c;
}

std::size_t Column::size() const {
  switch (kind) {
    case Kind::String:
      return strings.size();
    case Kind::Double:
      return doubles.size();
    case Kind::Int8:
      return int8s.size();
  }
  return 0;
}

// ---------------------------------------------------------------------------------- Object

Object::Object(Handle handle, std::string file, std::string path)
    : handle_(std::move(handle)), file_(std::move(file)), path_(std::move(path)) {}

std::string Object::child_path(const std::string& name) const {
  return path_ == "/" ? "/" + name : path_ + "/" + name;
}

std::string Object::where() const { return fmt::format("file '{}', object '{}'", file_, path_); }

void Object::fail(const std::string& what) const {
  throw IoError(fmt::format("{}: {}: {}{}", file_, path_, what, hdf5_message()));
}

namespace {
// Create attribute `name`, replacing one of that name. Objects are written once, so the create
// is tried first and the look-up (a second search of the object header) made only if it fails.
Handle create_attribute(const Object& o, const std::string& name, hid_t file_type, hid_t space) {
  Handle attr(H5Acreate2(o.id(), name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT));
  if (attr) return attr;
  // (every HDF5 call clears the error stack: the second create gives HDF5's message)
  if (H5Aexists(o.id(), name.c_str()) > 0 && H5Adelete(o.id(), name.c_str()) < 0)
    o.fail("cannot replace attribute '" + name + "'");
  attr = Handle(H5Acreate2(o.id(), name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT));
  if (!attr) o.fail("cannot create attribute '" + name + "'");
  return attr;
}

void write_scalar_attribute(const Object& o, const std::string& name, hid_t file_type,
                            hid_t mem_type, const void* value) {
  Handle attr = create_attribute(o, name, file_type, scalar_space());
  if (H5Awrite(attr.get(), mem_type, value) < 0) o.fail("cannot write attribute '" + name + "'");
}

// Open attribute `name`; only when that fails is it looked up, to tell missing from unreadable.
Handle open_attribute(const Object& o, const std::string& name) {
  Handle attr(H5Aopen(o.id(), name.c_str(), H5P_DEFAULT));
  if (attr) return attr;
  if (H5Aexists(o.id(), name.c_str()) <= 0) o.fail("missing attribute '" + name + "'");
  attr = Handle(H5Aopen(o.id(), name.c_str(), H5P_DEFAULT));  // again, for HDF5's message
  if (!attr) o.fail("cannot open attribute '" + name + "'");
  return attr;
}

// Scalar attributes only: a one-element array is accepted too.
void require_single(const Object& o, hid_t attr, const std::string& name) {
  Handle space(H5Aget_space(attr));
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    o.fail("attribute '" + name + "' is not a single value");
}

template <class T>
T read_numeric_attribute(const Object& o, const std::string& name, hid_t mem_type) {
  Handle attr = open_attribute(o, name);
  require_single(o, attr.get(), name);
  Handle type(H5Aget_type(attr.get()));
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) o.fail("attribute '" + name + "' is not a number");
  T value{};
  if (H5Aread(attr.get(), mem_type, &value) < 0) o.fail("cannot read attribute '" + name + "'");
  return value;
}
}  // namespace

void Object::write_attribute(const std::string& name, const std::string& value) const {
  // Variable length: h5py and h5dump show these as plain strings.
  const char* p = value.c_str();
  write_scalar_attribute(*this, name, variable_string_type(), variable_string_type(), &p);
}

void Object::write_attribute(const std::string& name, const char* value) const {
  write_attribute(name, std::string(value));
}

void Object::write_attribute(const std::string& name, long long value) const {
  write_scalar_attribute(*this, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, &value);
}

void Object::write_attribute(const std::string& name, int value) const {
  write_scalar_attribute(*this, name, H5T_STD_I32LE, H5T_NATIVE_INT, &value);
}

void Object::write_attribute(const std::string& name, double value) const {
  write_scalar_attribute(*this, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void Object::write_attribute(const std::string& name,
                             const std::vector<std::string>& values) const {
  const hid_t type = variable_string_type();
  const hsize_t n = values.size();
  Handle space(values.empty() ? H5Screate(H5S_NULL) : H5Screate_simple(1, &n, nullptr));
  if (!space) fail("cannot create the dataspace of attribute '" + name + "'");
  Handle attr = create_attribute(*this, name, type, space.get());
  auto p = pointers(values);
  if (!values.empty() && H5Awrite(attr.get(), type, p.data()) < 0)
    fail("cannot write attribute '" + name + "'");
}

bool Object::has_attribute(const std::string& name) const {
  const htri_t e = H5Aexists(id(), name.c_str());
  if (e < 0) fail("cannot look up attribute '" + name + "'");
  return e > 0;
}

std::string Object::read_string_attribute(const std::string& name) const {
  Handle attr = open_attribute(*this, name);
  require_single(*this, attr.get(), name);
  Handle type(H5Aget_type(attr.get()));
  const hid_t a = attr.get();
  auto read = [a](hid_t mem, void* buffer) { return H5Aread(a, mem, buffer); };
  auto fail_here = [&](const std::string& what) { fail("attribute '" + name + "': " + what); };
  return read_text(type.get(), 1, read, fail_here).front();
}

std::vector<std::string> Object::read_strings_attribute(const std::string& name) const {
  Handle attr = open_attribute(*this, name);
  Handle space(H5Aget_space(attr.get()));
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) fail("attribute '" + name + "': cannot get its size");
  Handle type(H5Aget_type(attr.get()));
  const hid_t a = attr.get();
  auto read = [a](hid_t mem, void* buffer) { return H5Aread(a, mem, buffer); };
  auto fail_here = [&](const std::string& what) { fail("attribute '" + name + "': " + what); };
  return read_text(type.get(), static_cast<std::size_t>(n), read, fail_here);
}

long long Object::read_int_attribute(const std::string& name) const {
  return read_numeric_attribute<long long>(*this, name, H5T_NATIVE_LLONG);
}

double Object::read_double_attribute(const std::string& name) const {
  return read_numeric_attribute<double>(*this, name, H5T_NATIVE_DOUBLE);
}

// ---------------------------------------------------------------------------------- Dataset

Handle Dataset::space() const {
  Handle s(H5Dget_space(id()));
  if (!s) fail("cannot get dataspace");
  return s;
}

Handle Dataset::type() const {
  Handle t(H5Dget_type(id()));
  if (!t) fail("cannot get datatype");
  return t;
}

std::vector<hsize_t> Dataset::shape() const {
  Handle s = space();
  const int rank = H5Sget_simple_extent_ndims(s.get());
  if (rank < 0) fail("cannot get rank");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(s.get(), dims.data(), nullptr);
  return dims;
}

std::size_t Dataset::size() const { return product(shape()); }

void Dataset::read_into(hid_t mem_type, void* buffer) const {
  const std::size_t n = size();
  if (n == 0) return;
  if (H5Dread(id(), mem_type, H5S_ALL, H5S_ALL, transfer_plist(), buffer) < 0) fail("cannot read");
}

std::vector<double> Dataset::read_doubles() const {
  std::vector<double> v(size());
  read_into(H5T_NATIVE_DOUBLE, v.data());
  return v;
}

std::vector<int> Dataset::read_ints() const {
  std::vector<int> v(size());
  read_into(H5T_NATIVE_INT, v.data());
  return v;
}

std::vector<std::int8_t> Dataset::read_int8s() const {
  std::vector<std::int8_t> v(size());
  read_into(H5T_NATIVE_INT8, v.data());
  return v;
}

std::vector<std::string> Dataset::read_strings() const {
  Handle t = type();
  const hid_t d = id();
  auto read = [d](hid_t mem, void* buffer) {
    return H5Dread(d, mem, H5S_ALL, H5S_ALL, transfer_plist(), buffer);
  };
  return read_text(t.get(), size(), read, [this](const std::string& what) { fail(what); });
}

std::string Dataset::read_string() const {
  auto v = read_strings();
  if (v.size() != 1) fail(fmt::format("expected one string, found {}", v.size()));
  return v.front();
}

std::vector<std::complex<double>> Dataset::read_complex() const {
  Handle t = type();
  if (H5Tget_class(t.get()) != H5T_COMPOUND || H5Tget_member_index(t.get(), "r") < 0 ||
      H5Tget_member_index(t.get(), "i") < 0)
    fail("not a complex compound {r, i}");
  Handle mem = complex_type(H5T_NATIVE_DOUBLE);
  // std::complex<double> is laid out as double[2]: {r, i}
  std::vector<std::complex<double>> v(size());
  read_into(mem.get(), v.data());
  return v;
}

namespace {

// In-memory layout of one table member; strings as char* (variable) or char[size] (fixed).
struct Member {
  std::string name;
  Column::Kind kind;
  bool variable = false;
  std::size_t size = 0, offset = 0;
};

std::size_t aligned(std::size_t offset, std::size_t size) {
  const std::size_t a = std::min<std::size_t>(size, alignof(std::max_align_t));
  return (offset + a - 1) / a * a;
}

Handle member_type(const Member& m) {
  switch (m.kind) {
    case Column::Kind::String:
      return string_type(m.variable ? StringStorage::Variable : StringStorage::Fixed, m.size);
    case Column::Kind::Double:
      return Handle(H5Tcopy(H5T_NATIVE_DOUBLE));
    case Column::Kind::Int8:
      return Handle(H5Tcopy(H5T_NATIVE_INT8));
  }
  return Handle();
}

// Lay the members out in memory (natural alignment); returns the row size.
std::size_t lay_out(std::vector<Member>& members) {
  std::size_t offset = 0;
  for (auto& m : members) {
    const std::size_t align = m.kind == Column::Kind::String && !m.variable ? 1 : m.size;
    m.offset = aligned(offset, align);
    offset = m.offset + m.size;
  }
  return aligned(offset, alignof(double));
}

Handle compound_type(const std::vector<Member>& members, std::size_t row) {
  Handle t(H5Tcreate(H5T_COMPOUND, std::max<std::size_t>(row, 1)));
  for (const auto& m : members) {
    Handle mt = member_type(m);
    H5Tinsert(t.get(), m.name.c_str(), m.offset, mt.get());
  }
  return t;
}

Member member_for(const Column& c, StringStorage storage) {
  Member m{c.name, c.kind};
  if (c.kind == Column::Kind::String) {
    m.variable = storage == StringStorage::Variable;
    m.size = m.variable ? sizeof(char*) : std::max<std::size_t>(longest(c.strings), 1);
  } else {
    m.size = c.kind == Column::Kind::Double ? sizeof(double) : 1;
  }
  return m;
}

void pack_column(const Column& c, const Member& m, std::size_t row,
                 std::vector<unsigned char>& buf) {
  for (std::size_t i = 0; i < c.size(); ++i) {
    unsigned char* field = buf.data() + i * row + m.offset;
    switch (c.kind) {
      case Column::Kind::String:
        if (m.variable) {
          const char* p = c.strings[i].c_str();
          std::memcpy(field, &p, sizeof p);
        } else {
          std::memcpy(field, c.strings[i].data(), c.strings[i].size());
        }
        break;
      case Column::Kind::Double:
        std::memcpy(field, &c.doubles[i], sizeof(double));
        break;
      case Column::Kind::Int8:
        std::memcpy(field, &c.int8s[i], 1);
        break;
    }
  }
}

Member member_from_file(hid_t file_type, unsigned index) {
  char* name = H5Tget_member_name(file_type, index);
  Member m{name ? name : "", Column::Kind::Double};
  H5free_memory(name);
  Handle mt(H5Tget_member_type(file_type, index));
  const H5T_class_t cls = H5Tget_class(mt.get());
  if (cls == H5T_STRING) {
    m.kind = Column::Kind::String;
    m.variable = H5Tis_variable_str(mt.get()) > 0;
    m.size = m.variable ? sizeof(char*) : H5Tget_size(mt.get());
  } else if (cls == H5T_INTEGER && H5Tget_size(mt.get()) == 1) {
    m.kind = Column::Kind::Int8;
    m.size = 1;
  } else {
    m.size = sizeof(double);  // other numbers are converted to double
  }
  return m;
}

Column unpack_column(const Member& m, std::size_t n, std::size_t row,
                     const std::vector<unsigned char>& buf) {
  Column c;
  c.name = m.name;
  c.kind = m.kind;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char* field = buf.data() + i * row + m.offset;
    if (m.kind == Column::Kind::String && m.variable) {
      char* p = nullptr;
      std::memcpy(&p, field, sizeof p);
      c.strings.emplace_back(p ? p : "");
      H5free_memory(p);
    } else if (m.kind == Column::Kind::String) {
      const char* s = reinterpret_cast<const char*>(field);
      c.strings.emplace_back(s, strnlen(s, m.size));
    } else if (m.kind == Column::Kind::Double) {
      double v;
      std::memcpy(&v, field, sizeof v);
      c.doubles.push_back(v);
    } else {
      c.int8s.push_back(static_cast<std::int8_t>(*field));
    }
  }
  return c;
}

}  // namespace

Table Dataset::read_table() const {
  Handle t = type();
  if (H5Tget_class(t.get()) != H5T_COMPOUND) fail("not a compound table");
  std::vector<Member> members;
  const int count = H5Tget_nmembers(t.get());
  for (int k = 0; k < count; ++k)
    members.push_back(member_from_file(t.get(), static_cast<unsigned>(k)));
  const std::size_t row = lay_out(members);
  Handle mem = compound_type(members, row);
  const std::size_t n = size();
  std::vector<unsigned char> buf(n * row, 0);
  read_into(mem.get(), buf.data());
  Table table;
  for (const auto& m : members) table.push_back(unpack_column(m, n, row, buf));
  return table;
}

void Dataset::make_dimension_scale(const std::string& name) const {
  if (H5DSset_scale(id(), name.c_str()) < 0) fail("cannot make a dimension scale");
}

void Dataset::attach_as_scale(const std::vector<const Dataset*>& datasets, unsigned dim) const {
  for (const Dataset* d : datasets) {
    if (dim >= d->shape().size()) d->fail(fmt::format("no dimension {} to attach a scale to", dim));
    if (H5DSattach_scale(d->id(), id(), dim) < 0) d->fail("cannot attach the dimension scale " + path());
  }
}

// ---------------------------------------------------------------------------------- Group

Group Group::create_group(const std::string& name) const {
  Handle g(H5Gcreate2(id(), name.c_str(), link_create_plist(), group_create_plist(), H5P_DEFAULT));
  if (!g) fail("cannot create group '" + name + "'");
  return Group(std::move(g), file_, child_path(name));
}

// Open first and look the name up only when that fails (to tell missing from unreadable): one
// search of the group instead of two. A name with '/' is a path, never a member.
Group Group::open_group(const std::string& name) const {
  Handle g;
  if (!name.empty() && name.find('/') == std::string::npos)
    g = Handle(H5Gopen2(id(), name.c_str(), H5P_DEFAULT));
  if (!g) {
    if (!contains(name)) fail("missing group '" + name + "'");
    g = Handle(H5Gopen2(id(), name.c_str(), H5P_DEFAULT));  // again, for HDF5's message
    if (!g) fail("cannot open group '" + name + "'");
  }
  return Group(std::move(g), file_, child_path(name));
}

Dataset Group::open_dataset(const std::string& name) const {
  Handle d;
  if (!name.empty() && name.find('/') == std::string::npos)
    d = Handle(H5Dopen2(id(), name.c_str(), H5P_DEFAULT));
  if (!d) {
    if (!contains(name)) fail("missing dataset '" + name + "'");
    d = Handle(H5Dopen2(id(), name.c_str(), H5P_DEFAULT));  // again, for HDF5's message
    if (!d) fail("cannot open dataset '" + name + "'");
  }
  return Dataset(std::move(d), file_, child_path(name));
}

bool Group::contains(const std::string& name) const {
  if (name.empty() || name.find('/') != std::string::npos) return false;
  const htri_t e = H5Lexists(id(), name.c_str(), H5P_DEFAULT);
  if (e < 0) fail("cannot look up '" + name + "'");
  return e > 0;
}

namespace {
herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> Group::member_names() const {
  std::vector<std::string> names;
  hsize_t index = 0;
  if (H5Literate(id(), H5_INDEX_NAME, H5_ITER_INC, &index, collect_name, &names) < 0)
    fail("cannot list members");
  return names;
}

Dataset Group::create_dataset(const std::string& name, hid_t file_type,
                              const std::vector<hsize_t>& shape) const {
  Handle space = simple_space(shape);
  if (!space) fail("cannot create the dataspace of dataset '" + name + "'");
  const std::size_t bytes = product(shape) * H5Tget_size(file_type);
  const hid_t dcpl = bytes <= kCompactBytes ? compact_dataset_create_plist() : dataset_create_plist();
  Handle d(H5Dcreate2(id(), name.c_str(), file_type, space.get(), link_create_plist(), dcpl,
                      H5P_DEFAULT));
  if (!d) fail("cannot create dataset '" + name + "'");
  return Dataset(std::move(d), file_, child_path(name));
}

Dataset Group::write_numeric(const std::string& name, hid_t file_type, hid_t mem_type,
                             const void* data, std::size_t count,
                             std::vector<hsize_t> shape) const {
  if (shape.empty()) shape = {count};
  if (product(shape) != count)
    fail(fmt::format("dataset '{}': {} values do not fill its shape", name, count));
  Dataset d = create_dataset(name, file_type, shape);
  if (count > 0) {
    if (H5Dwrite(d.id(), mem_type, H5S_ALL, H5S_ALL, transfer_plist(), data) < 0) d.fail("cannot write");
  }
  return d;
}

Dataset Group::write_doubles(const std::string& name, const std::vector<double>& values,
                             std::vector<hsize_t> shape) const {
  return write_numeric(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.data(), values.size(),
                       std::move(shape));
}

Dataset Group::write_ints(const std::string& name, const std::vector<int>& values,
                          std::vector<hsize_t> shape) const {
  return write_numeric(name, H5T_STD_I32LE, H5T_NATIVE_INT, values.data(), values.size(),
                       std::move(shape));
}

Dataset Group::write_int8s(const std::string& name, const std::vector<std::int8_t>& values,
                           std::vector<hsize_t> shape) const {
  return write_numeric(name, H5T_STD_I8LE, H5T_NATIVE_INT8, values.data(), values.size(),
                       std::move(shape));
}

Dataset Group::write_complex(const std::string& name,
                             const std::vector<std::complex<double>>& values,
                             std::vector<hsize_t> shape) const {
  Handle file_type = complex_type(H5T_IEEE_F64LE);
  Handle mem_type = complex_type(H5T_NATIVE_DOUBLE);
  return write_numeric(name, file_type.get(), mem_type.get(), values.data(), values.size(),
                       std::move(shape));
}

namespace {
void write_text(const Dataset& d, const std::vector<std::string>& values, StringStorage storage,
                hid_t type, std::size_t size) {
  if (values.empty()) return;
  herr_t status;
  if (storage == StringStorage::Variable) {
    auto p = pointers(values);
    status = H5Dwrite(d.id(), type, H5S_ALL, H5S_ALL, transfer_plist(), p.data());
  } else {
    auto buffer = pack_fixed(values, size);
    status = H5Dwrite(d.id(), type, H5S_ALL, H5S_ALL, transfer_plist(), buffer.data());
  }
  if (status < 0) d.fail("cannot write");
}
}  // namespace

Dataset Group::write_strings(const std::string& name, const std::vector<std::string>& values,
                             StringStorage storage) const {
  const std::size_t size = std::max<std::size_t>(longest(values), 1);
  Handle type = string_type(storage, size);
  Dataset d = create_dataset(name, type.get(), {values.size()});
  write_text(d, values, storage, type.get(), size);
  return d;
}

Dataset Group::write_string(const std::string& name, const std::string& value,
                            StringStorage storage) const {
  const std::size_t size = std::max<std::size_t>(value.size(), 1);
  Handle type = string_type(storage, size);
  Dataset d = create_dataset(name, type.get(), {});
  write_text(d, {value}, storage, type.get(), size);
  return d;
}

Dataset Group::write_table(const std::string& name, const Table& table,
                           StringStorage storage) const {
  const std::size_t n = table.empty() ? 0 : table.front().size();
  std::vector<Member> members;
  for (const auto& c : table) {
    if (c.size() != n)
      fail(fmt::format("table '{}': column '{}' has {} rows, not {}", name, c.name, c.size(), n));
    members.push_back(member_for(c, storage));
  }
  const std::size_t row = lay_out(members);
  Handle mem = compound_type(members, row);
  Handle file_type(H5Tcopy(mem.get()));
  H5Tpack(file_type.get());  // no padding bytes in the file
  Dataset d = create_dataset(name, file_type.get(), {n});
  std::vector<unsigned char> buf(n * row, 0);
  for (std::size_t k = 0; k < table.size(); ++k) pack_column(table[k], members[k], row, buf);
  if (n > 0) {
    if (H5Dwrite(d.id(), mem.get(), H5S_ALL, H5S_ALL, transfer_plist(), buf.data()) < 0)
      d.fail("cannot write");
  }
  return d;
}

// ---------------------------------------------------------------------------------- File

File File::create(const std::string& path, std::size_t user_block) {
  silence_hdf5();
  Handle fcpl = untimed_plist(H5P_FILE_CREATE);  // the root group, too, without times
  // Bytes before the superblock that HDF5 skips (a power of two >= 512): room for a seal.
  if (user_block > 0 && H5Pset_userblock(fcpl.get(), user_block) < 0)
    fail_file(path, "cannot reserve a user block");
  Handle fapl = make_plist(H5P_FILE_ACCESS);
  // Pinned format (1.8 objects, readable by HDF5 >= 1.8): output does not change with the
  // library's defaults. Strong close: close() really flushes and closes everything.
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()));
  if (!f) fail_file(path, "cannot create HDF5 file");
  return File(std::move(f), path, "/");
}

File File::open(const std::string& path) {
  silence_hdf5();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(fmt::format("{}: no such file", path));
  if (std::filesystem::is_directory(path, ec))
    throw IoError(fmt::format("{}: is a directory", path));
  const htri_t hdf5 = H5Fis_hdf5(path.c_str());
  if (hdf5 < 0) fail_file(path, "cannot read");
  if (hdf5 == 0) throw IoError(fmt::format("{}: not an HDF5 file", path));
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f) fail_file(path, "cannot open HDF5 file");
  return File(std::move(f), path, "/");
}

File File::create_in_memory(const std::string& name, std::size_t user_block,
                            std::size_t increment) {
  silence_hdf5();
  Handle fcpl = untimed_plist(H5P_FILE_CREATE);
  if (user_block > 0 && H5Pset_userblock(fcpl.get(), user_block) < 0)
    fail_file(name, "cannot reserve a user block");
  Handle fapl = make_plist(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);  // as File::create
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  if (H5Pset_fapl_core(fapl.get(), std::max<std::size_t>(increment, 4096), 0) < 0)
    fail_file(name, "cannot select HDF5's in-memory driver");
  // Under a name no file can have: H5Fcreate first tries to open the name (to see whether the
  // file is open already), and the core driver reads an existing file of that name whole into
  // memory: the previous result file at the output path, every run (issue 14). `name` stays
  // the one in messages.
  static std::atomic<unsigned long> created{0};
  const std::string memory_name = fmt::format("/proc/self/ccflutter-new-image-{}", created++);
  Handle f(H5Fcreate(memory_name.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()));
  if (!f) fail_file(name, "cannot create HDF5 file in memory");
  return File(std::move(f), name, "/");
}

namespace {

// Bob Jenkins' lookup3 hashlittle() read byte by byte, as HDF5's H5_checksum_lookup3 (the
// checksum of its version 2+ metadata, not in its public API).
std::uint32_t lookup3(const unsigned char* k, std::size_t length) {
  const auto rot = [](std::uint32_t x, int n) { return (x << n) | (x >> (32 - n)); };
  std::uint32_t a, b, c;
  a = b = c = 0xdeadbeefu + static_cast<std::uint32_t>(length);
  const auto word = [&](std::size_t i, std::size_t n) {  // little-endian, n <= 4 bytes
    std::uint32_t w = 0;
    for (std::size_t j = 0; j < n; ++j) w += static_cast<std::uint32_t>(k[i + j]) << (8 * j);
    return w;
  };
  for (; length > 12; length -= 12, k += 12) {
    a += word(0, 4), b += word(4, 4), c += word(8, 4);
    a -= c, a ^= rot(c, 4), c += b;
    b -= a, b ^= rot(a, 6), a += c;
    c -= b, c ^= rot(b, 8), b += a;
    a -= c, a ^= rot(c, 16), c += b;
    b -= a, b ^= rot(a, 19), a += c;
    c -= b, c ^= rot(b, 4), b += a;
  }
  if (length == 0) return c;
  a += word(0, std::min<std::size_t>(length, 4));
  if (length > 4) b += word(4, std::min<std::size_t>(length - 4, 4));
  if (length > 8) c += word(8, length - 8);
  c ^= b, c -= rot(b, 14);
  a ^= c, a -= rot(c, 11);
  b ^= a, b -= rot(a, 25);
  c ^= b, c -= rot(b, 16);
  a ^= c, a -= rot(c, 4);
  b ^= a, b -= rot(a, 14);
  c ^= b, c -= rot(b, 24);
  return c;
}

// HDF5 1.10.8's H5Fget_file_image clears the "open for writing" flag in the image's version 2
// superblock but leaves the checksum of the flagged one, so the image does not open. Recompute
// it: signature (8), version, offset size, length size, flags (1 each), four addresses, checksum.
// The image starts at byte `from` of `image`.
void fix_superblock_checksum(std::string& image, std::size_t from, const std::string& name) {
  auto* b = reinterpret_cast<unsigned char*>(image.data()) + from;
  const std::size_t size = image.size() - from;
  if (size < 12 || std::memcmp(b, "\x89HDF\r\n\x1a\n", 8) != 0)
    throw IoError(fmt::format("{}: the HDF5 image does not start with a superblock", name));
  if (b[8] < 2) return;  // versions 0 and 1 have no checksum
  const std::size_t covered = 12 + 4 * static_cast<std::size_t>(b[9]);
  if (size < covered + 4) throw IoError(fmt::format("{}: truncated HDF5 image", name));
  const std::uint32_t sum = lookup3(b, covered);
  for (int j = 0; j < 4; ++j) b[covered + j] = static_cast<unsigned char>(sum >> (8 * j));
}

}  // namespace

std::string File::close_to_image(std::size_t room) {
  if (!handle_) fail_file(file_, "file already closed");
  if (H5Fflush(handle_.get(), H5F_SCOPE_GLOBAL) < 0) fail_file(file_, "cannot flush HDF5 file");
  const ssize_t size = H5Fget_file_image(handle_.get(), nullptr, 0);
  if (size < 0) fail_file(file_, "cannot take the HDF5 file image");
  std::string image(room + static_cast<std::size_t>(size), '\0');
  if (size > 0 &&
      H5Fget_file_image(handle_.get(), image.data() + room, static_cast<std::size_t>(size)) != size)
    fail_file(file_, "cannot copy the HDF5 file image");
  close();
  fix_superblock_checksum(image, room, file_);
  return image;
}

File File::open_image(const std::string& name, const std::string& bytes) {
  silence_hdf5();
  if (bytes.size() < 8 || bytes.empty()) throw IoError(fmt::format("{}: not an HDF5 file", name));
  Handle fapl = make_plist(H5P_FILE_ACCESS);
  if (H5Pset_fapl_core(fapl.get(), std::size_t{1} << 16, 0) < 0 ||
      H5Pset_file_image(fapl.get(), const_cast<char*>(bytes.data()), bytes.size()) < 0)
    fail_file(name, "cannot hand the file image to HDF5");
  // The core driver refuses an image whose name exists on disk, and HDF5 takes two open files
  // of one name for the same file: each image gets its own name that no file can have.
  static std::atomic<unsigned long> images{0};
  const std::string image_name = fmt::format("/proc/self/ccflutter-image-{}", images++);
  Handle f(H5Fopen(image_name.c_str(), H5F_ACC_RDONLY, fapl.get()));
  if (!f) fail_file(name, "cannot open HDF5 file");
  return File(std::move(f), name, "/");
}

// ------------------------------------------------------------------ images opened in place

ImageBuffer::ImageBuffer(std::size_t size) : size_(size) {
  // Large images in transparent huge pages where the system allows them: a 40 MB result file
  // otherwise costs 10 000 page faults to read in (a tenth of a cached rerun's CPU time).
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  if (size >= kHuge) {
    data_ = static_cast<char*>(std::aligned_alloc(kHuge, (size + kHuge - 1) / kHuge * kHuge));
    if (data_) ::madvise(data_, (size + kHuge - 1) / kHuge * kHuge, MADV_HUGEPAGE);  // a hint
  } else {
    data_ = static_cast<char*>(std::malloc(std::max<std::size_t>(size, 1)));
  }
  if (!data_) throw std::bad_alloc();
}
ImageBuffer::~ImageBuffer() { std::free(data_); }
ImageBuffer::ImageBuffer(ImageBuffer&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}
ImageBuffer& ImageBuffer::operator=(ImageBuffer&& other) noexcept {
  if (this != &other) {
    std::free(data_);
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
  }
  return *this;
}

namespace {

// HDF5's file image callbacks (H5Pset_file_image_callbacks) that hand the core driver the
// caller's buffer instead of copies: the property lists and the open file all use `data`; a
// growing file reallocs it; nothing is freed by HDF5 (the ImageBuffer owns it).
struct InPlace {
  char** data;
  std::size_t* size;
};

void* in_place_malloc(std::size_t, H5FD_file_image_op_t, void* udata) {
  return *static_cast<InPlace*>(udata)->data;
}
void* in_place_memcpy(void* dest, const void* src, std::size_t size, H5FD_file_image_op_t, void*) {
  if (dest != src) std::memcpy(dest, src, size);  // never: every buffer is the same one
  return dest;
}
void* in_place_realloc(void* ptr, std::size_t size, H5FD_file_image_op_t, void* udata) {
  auto* u = static_cast<InPlace*>(udata);
  void* grown = std::realloc(ptr, std::max<std::size_t>(size, 1));
  if (!grown) return nullptr;
  *u->data = static_cast<char*>(grown);
  *u->size = size;
  return grown;
}
herr_t in_place_free(void*, H5FD_file_image_op_t, void*) { return 0; }
void* in_place_udata_copy(void* udata) { return udata; }
herr_t in_place_udata_free(void*) { return 0; }

}  // namespace

File File::open_in_place(const std::string& name, ImageBuffer& image) {
  silence_hdf5();
  if (image.size() < 8) throw IoError(fmt::format("{}: not an HDF5 file", name));
  // The callbacks' data must live as long as the file: kept with the image's pointers.
  static thread_local InPlace udata;
  udata = InPlace{&image.data_, &image.size_};
  H5FD_file_image_callbacks_t callbacks{in_place_malloc,   in_place_memcpy,     in_place_realloc,
                                        in_place_free,     in_place_udata_copy, in_place_udata_free,
                                        &udata};
  Handle fapl = make_plist(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);  // as File::create
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  if (H5Pset_fapl_core(fapl.get(), std::size_t{1} << 16, 0) < 0 ||
      H5Pset_file_image_callbacks(fapl.get(), &callbacks) < 0 ||
      H5Pset_file_image(fapl.get(), image.data(), image.size()) < 0)
    fail_file(name, "cannot hand the file image to HDF5");
  static std::atomic<unsigned long> images{0};
  const std::string image_name = fmt::format("/proc/self/ccflutter-in-place-{}", images++);
  Handle f(H5Fopen(image_name.c_str(), H5F_ACC_RDWR, fapl.get()));
  if (!f) fail_file(name, "cannot open HDF5 file");
  return File(std::move(f), name, "/");
}

void File::close_in_place(ImageBuffer& image) {
  close();
  // The file ends at the end-of-file address of its superblock (version 2 or 3: signature 8,
  // version, offset size, length size, flags, then base, extension and end-of-file addresses;
  // HDF5 writes the last as an absolute address); the core driver's buffer may be longer.
  const char* data = image.data();
  std::size_t at = 0;
  while (at + 48 <= image.size() && std::memcmp(data + at, "\x89HDF\r\n\x1a\n", 8) != 0)
    at = at == 0 ? 512 : at * 2;  // where HDF5 looks for a superblock
  if (at + 48 > image.size() || (data[at + 8] != 2 && data[at + 8] != 3) || data[at + 9] != 8)
    fail_file(file_, "the image has no version 2 superblock with 8-byte addresses");
  std::uint64_t eof = 0;
  for (int j = 0; j < 8; ++j)
    eof |= static_cast<std::uint64_t>(static_cast<unsigned char>(data[at + 28 + j])) << (8 * j);
  if (eof > image.size() || eof < at) fail_file(file_, "the image is shorter than its superblock says");
  image.size_ = static_cast<std::size_t>(eof);
}

void File::close() {
  if (!handle_) return;
  if (H5Fclose(handle_.release()) < 0) fail_file(file_, "cannot close (write) HDF5 file");
}

bool is_hdf5(const std::string& path) {
  silence_hdf5();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  const htri_t r = H5Fis_hdf5(path.c_str());
  H5Eclear2(H5E_DEFAULT);
  return r > 0;
}

}  // namespace ccflutter::io::h5
