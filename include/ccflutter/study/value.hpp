#pragma once
// A YAML document as a tree that remembers where every node came from (file, line, column),
// so that layered study files, --set overrides and sweeps still report problems at the place
// the user wrote them. Maps keep their written order.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ccflutter/core/error.hpp"

namespace ccflutter::study {

struct SourceLocation {
  std::shared_ptr<const std::string> file;  ///< null: not from a file (e.g. built in code)
  int line = 0;                              ///< 1-based, 0 = unknown
  int column = 0;                            ///< 1-based
  std::string file_name() const { return file ? *file : std::string(); }
};

class Value {
 public:
  enum class Kind { Null, Scalar, Sequence, Map };
  struct Entry;

  Value() = default;
  static Value null(SourceLocation loc = {});
  static Value scalar(std::string text, SourceLocation loc = {}, bool quoted = false);
  static Value number(double x, SourceLocation loc = {});
  static Value sequence(SourceLocation loc = {});
  static Value map(SourceLocation loc = {});

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::Null; }
  bool is_scalar() const { return kind_ == Kind::Scalar; }
  bool is_sequence() const { return kind_ == Kind::Sequence; }
  bool is_map() const { return kind_ == Kind::Map; }
  const SourceLocation& location() const { return location_; }
  void set_location(SourceLocation loc) { location_ = std::move(loc); }

  /// Scalar text as written (unquoted).
  const std::string& text() const { return text_; }
  /// The scalar was quoted in the source: always a string, never a number.
  bool quoted() const { return quoted_; }
  /// The scalar as a number (YAML core schema: decimal, exponent, .inf, .nan); nullopt if not one.
  std::optional<double> as_number() const;
  /// The scalar as a boolean (true/false only).
  std::optional<bool> as_bool() const;

  const std::vector<Value>& items() const { return items_; }
  std::vector<Value>& items() { return items_; }
  void push_back(Value v) { items_.push_back(std::move(v)); }

  const std::vector<Entry>& entries() const { return entries_; }
  std::vector<Entry>& entries() { return entries_; }
  const Value* find(const std::string& key) const;
  Value* find(const std::string& key);
  /// Insert or replace (keeping the position of an existing key).
  void set(const std::string& key, Value v, SourceLocation key_location = {});
  bool erase(const std::string& key);

  /// Human-readable kind, for messages ("a number", "a map", ...).
  std::string kind_name() const;

 private:
  Kind kind_ = Kind::Null;
  std::string text_;
  bool quoted_ = false;
  std::vector<Value> items_;
  std::vector<Entry> entries_;
  SourceLocation location_;
};

struct Value::Entry {
  std::string key;
  SourceLocation key_location;
  Value value;
};

/// Parse YAML text; problems (syntax, duplicate keys, aliases to unsupported nodes) throw
/// InputError located in `origin`.
Value parse_yaml(const std::string& text, const std::string& origin);
/// Read and parse a file; a missing or unreadable file throws InputError naming it. `text`, if
/// given, receives what was read (the file is read once: /dev/stdin or a pipe cannot be re-read).
Value load_yaml_file(const std::string& path, std::string* text = nullptr);
/// Read a config, study or table file for parsing: at most kMaxInputFileBytes, no NUL bytes
/// (InputError naming the file otherwise).
std::string read_input_text(const std::string& path);
/// Read a whole file into memory (throws IoError).
std::string read_file(const std::string& path);
/// Largest config, study or airfoil table file read [bytes]: yaml-cpp parses about 1.5 MB/s of
/// small scalars, so a bigger file is a mistake (or a device such as /dev/zero), not an input.
constexpr std::size_t kMaxInputFileBytes = std::size_t{8} << 20;
/// Read a whole file of at most `max_bytes` (throws IoError, also when it is longer).
std::string read_file(const std::string& path, std::size_t max_bytes);

/// Block-style YAML of a tree (deterministic, for provenance and resolved configs).
std::string to_yaml(const Value& v);
/// Canonical one-line serialisation for hashing: sorted keys, numbers in shortest round-trip form.
std::string canonical(const Value& v);

/// Deep merge (maps recursively, scalars and sequences replaced): `over` onto `base`.
void deep_merge(Value& base, const Value& over);

/// The dotted path of `key` under `parent` ("wing" + "chord" -> "wing.chord"; "" + "wing" -> "wing").
std::string key_path(const std::string& parent, const std::string& key);

/// Follow a dotted path ("wing.chord"); null if absent.
const Value* find_path(const Value& root, const std::string& dotted);
/// Set a dotted path, creating maps on the way; a null value removes the key.
void set_path(Value& root, const std::string& dotted, Value v);

/// Shortest round-trip text of a double (what canonical() and to_yaml() write).
std::string format_number(double x);

}  // namespace ccflutter::study
