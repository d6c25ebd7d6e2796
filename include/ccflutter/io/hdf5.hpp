#pragma once
// Thin RAII layer over the HDF5 1.10 C API: owning handles, files, groups, datasets and
// attributes of double / int / int8 / string / complex {r, i} and compound tables of
// string / double / int8 columns. Every failure throws IoError naming the file and the object,
// with HDF5's own innermost message (its automatic error printing is switched off).
//
// Reproducible output: every group and dataset is created without modification times and the
// file format is pinned by fixed library version bounds, so the same content gives the same
// bytes. Only src/io uses this header; the HDF5 C headers go no further.

#include <hdf5.h>

#include <complex>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ccflutter::io::h5 {

/// An owning HDF5 identifier: closed with the H5?close of its type on destruction; move-only.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept;
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }
  /// Close now (errors ignored: for destructors). Use File::close() to see write errors.
  void reset() noexcept;
  /// Give up ownership without closing.
  hid_t release() noexcept;

 private:
  hid_t id_ = H5I_INVALID_HID;
};

/// How text is stored: variable-length (global heap) or fixed-length (padded to the longest).
/// String attributes are always variable-length UTF-8 (h5py shows them as str); datasets and
/// table members default to fixed-length. Both are byte-reproducible (HDF5 zeroes heap space).
enum class StringStorage { Variable, Fixed };

/// One column of a compound table; exactly one of the value vectors is used, by `kind`.
struct Column {
  enum class Kind { String, Double, Int8 };
  std::string name;
  Kind kind = Kind::Double;
  std::vector<std::string> strings;
  std::vector<double> doubles;
  std::vector<std::int8_t> int8s;

  static Column of_strings(std::string name, std::vector<std::string> values);
  static Column of_doubles(std::string name, std::vector<double> values);
  static Column of_int8s(std::string name, std::vector<std::int8_t> values);
  /// Number of rows.
  std::size_t size() const;
};
/// Columns of equal length, in member order.
using Table = std::vector<Column>;

/// A file, group or dataset: something that carries attributes. Knows its file and path for
/// error messages.
class Object {
 public:
  hid_t id() const { return handle_.get(); }
  const std::string& file_name() const { return file_; }
  /// Path inside the file, e.g. "/cases/fig08/velocity".
  const std::string& path() const { return path_; }

  void write_attribute(const std::string& name, const std::string& value) const;
  void write_attribute(const std::string& name, const char* value) const;
  void write_attribute(const std::string& name, long long value) const;
  void write_attribute(const std::string& name, int value) const;
  void write_attribute(const std::string& name, double value) const;
  /// A one-dimensional string-array attribute (empty: a null dataspace).
  void write_attribute(const std::string& name, const std::vector<std::string>& values) const;
  bool has_attribute(const std::string& name) const;
  /// A scalar string attribute (fixed or variable length).
  std::string read_string_attribute(const std::string& name) const;
  /// A scalar integer attribute (any integer type).
  long long read_int_attribute(const std::string& name) const;
  /// A scalar numeric attribute, converted to double.
  double read_double_attribute(const std::string& name) const;
  /// A string-array attribute (a scalar one gives one element).
  std::vector<std::string> read_strings_attribute(const std::string& name) const;

  /// "file 'x.h5', object '/a/b'": for messages.
  std::string where() const;
  /// Throw IoError "<what> (file '..', object '..'): <HDF5 message>".
  [[noreturn]] void fail(const std::string& what) const;

 protected:
  Object(Handle handle, std::string file, std::string path);
  std::string child_path(const std::string& name) const;

  Handle handle_;
  std::string file_, path_;
};

class Dataset : public Object {
 public:
  /// Extent per dimension ({} for a scalar).
  std::vector<hsize_t> shape() const;
  /// Number of elements (1 for a scalar).
  std::size_t size() const;

  std::vector<double> read_doubles() const;  ///< any numeric type, converted to double
  std::vector<int> read_ints() const;
  std::vector<std::int8_t> read_int8s() const;
  std::vector<std::string> read_strings() const;  ///< fixed or variable length
  /// A scalar (or one-element) string dataset.
  std::string read_string() const;
  /// A compound {r, i} of doubles.
  std::vector<std::complex<double>> read_complex() const;
  /// A compound table of string, floating and integer members (integers of 1 byte as Int8,
  /// wider ones as Double), in member order.
  Table read_table() const;

  /// Make this dataset a dimension scale (H5DSset_scale of the HDF5 high-level library).
  void make_dimension_scale(const std::string& name) const;
  /// Attach this scale to dimension `dim` of each of `datasets` (H5DSattach_scale).
  void attach_as_scale(const std::vector<const Dataset*>& datasets, unsigned dim) const;

 private:
  friend class Group;
  using Object::Object;
  Handle space() const;
  Handle type() const;
  void read_into(hid_t mem_type, void* buffer) const;
};

class Group : public Object {
 public:
  Group create_group(const std::string& name) const;
  Group open_group(const std::string& name) const;
  Dataset open_dataset(const std::string& name) const;
  /// Whether a link `name` exists directly in this group.
  bool contains(const std::string& name) const;
  /// Names of the links in this group, in name order.
  std::vector<std::string> member_names() const;

  /// `shape` {} means one-dimensional of values.size(); otherwise its product must match.
  Dataset write_doubles(const std::string& name, const std::vector<double>& values,
                        std::vector<hsize_t> shape = {}) const;
  Dataset write_ints(const std::string& name, const std::vector<int>& values,
                     std::vector<hsize_t> shape = {}) const;
  Dataset write_int8s(const std::string& name, const std::vector<std::int8_t>& values,
                      std::vector<hsize_t> shape = {}) const;
  Dataset write_complex(const std::string& name, const std::vector<std::complex<double>>& values,
                        std::vector<hsize_t> shape = {}) const;
  /// One-dimensional UTF-8 strings.
  Dataset write_strings(const std::string& name, const std::vector<std::string>& values,
                        StringStorage storage = StringStorage::Fixed) const;
  /// A scalar UTF-8 string.
  Dataset write_string(const std::string& name, const std::string& value,
                       StringStorage storage = StringStorage::Fixed) const;
  /// A one-dimensional compound table (zero rows allowed); strings stored as `storage`.
  Dataset write_table(const std::string& name, const Table& table,
                      StringStorage storage = StringStorage::Fixed) const;

 protected:
  friend class File;
  using Object::Object;

 private:
  Dataset create_dataset(const std::string& name, hid_t file_type,
                         const std::vector<hsize_t>& shape) const;
  Dataset write_numeric(const std::string& name, hid_t file_type, hid_t mem_type, const void* data,
                        std::size_t count, std::vector<hsize_t> shape) const;
};

/// A malloc'ed file image that HDF5 opens and changes where it lies (File::open_in_place): no
/// copy of a large file is made. Move-only.
class ImageBuffer {
 public:
  ImageBuffer() = default;
  explicit ImageBuffer(std::size_t size);  ///< `size` uninitialised bytes
  ~ImageBuffer();
  ImageBuffer(ImageBuffer&& other) noexcept;
  ImageBuffer& operator=(ImageBuffer&& other) noexcept;
  ImageBuffer(const ImageBuffer&) = delete;
  ImageBuffer& operator=(const ImageBuffer&) = delete;
  char* data() { return data_; }
  const char* data() const { return data_; }
  std::size_t size() const { return size_; }
  /// Give up the buffer (for std::free) and leave this empty.
  char* release() noexcept {
    size_ = 0;
    return std::exchange(data_, nullptr);
  }

 private:
  friend class File;
  char* data_ = nullptr;
  std::size_t size_ = 0;
};

class File : public Group {
 public:
  /// Create (truncate) `path` for writing, with reproducible-output settings.
  static File create(const std::string& path, std::size_t user_block = 0);
  /// Open an existing HDF5 file read-only; IoError if it is missing or not HDF5.
  static File open(const std::string& path);
  /// Flush and close, reporting any write error (the destructor closes silently).
  void close();

  /// A file built in memory (HDF5's core driver, no backing store): nothing touches the disk
  /// until the caller writes image() itself, so every write error is the caller's to check
  /// (libhdf5 1.10 can crash closing a file whose writes failed). `name` is for messages;
  /// `increment`: how the memory grows [bytes].
  static File create_in_memory(const std::string& name, std::size_t user_block = 0,
                               std::size_t increment = std::size_t{1} << 16);
  /// Flush, return the file's bytes and close it. The image starts at the superblock: a user
  /// block (its room reserved by create_in_memory) is for the caller to put in front: `room`
  /// zero bytes come before the image, so the caller can fill them in place (no copy).
  std::string close_to_image(std::size_t room = 0);
  /// Open the HDF5 file held in `bytes` read-only (HDF5 copies them); `name` is for messages.
  static File open_image(const std::string& name, const std::string& bytes);
  /// Open the HDF5 file in `image` (a user block may come first) for writing, in place: HDF5
  /// works on those bytes (and may grow them); `image` must outlive the File. close_in_place()
  /// leaves the changed file in `image`.
  static File open_in_place(const std::string& name, ImageBuffer& image);
  /// Close a file of open_in_place: `image` then holds exactly the file (up to the end-of-file
  /// address of its superblock).
  void close_in_place(ImageBuffer& image);

 private:
  using Group::Group;
};

/// True if `path` exists and has an HDF5 signature.
bool is_hdf5(const std::string& path);

}  // namespace ccflutter::io::h5
