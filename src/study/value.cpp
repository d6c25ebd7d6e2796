#include "ccflutter/study/value.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

namespace ccflutter::study {

// ---- construction and access -------------------------------------------------------------

Value Value::null(SourceLocation loc) {
  Value v;
  v.location_ = std::move(loc);
  return v;
}

Value Value::scalar(std::string text, SourceLocation loc, bool quoted) {
  Value v;
  v.kind_ = Kind::Scalar;
  v.text_ = std::move(text);
  v.quoted_ = quoted;
  v.location_ = std::move(loc);
  return v;
}

Value Value::number(double x, SourceLocation loc) { return scalar(format_number(x), std::move(loc)); }

Value Value::sequence(SourceLocation loc) {
  Value v;
  v.kind_ = Kind::Sequence;
  v.location_ = std::move(loc);
  return v;
}

Value Value::map(SourceLocation loc) {
  Value v;
  v.kind_ = Kind::Map;
  v.location_ = std::move(loc);
  return v;
}

namespace {

/// YAML 1.2 core schema float, decimal form: [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?
/// (by hand: a std::regex match cost a fifth of parsing a config).
bool is_decimal(const std::string& t) {
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t from = i;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i;
    return i - from;
  };
  if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
  const std::size_t integer = digits();
  if (i < t.size() && t[i] == '.') {
    ++i;
    if (digits() == 0 && integer == 0) return false;
  } else if (integer == 0) {
    return false;
  }
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
    if (digits() == 0) return false;
  }
  return i == t.size();
}

}  // namespace

std::optional<double> Value::as_number() const {
  if (kind_ != Kind::Scalar || quoted_) return std::nullopt;
  static const std::regex infinity(R"([-+]?\.(inf|Inf|INF))");
  static const std::regex nan(R"(\.(nan|NaN|NAN))");
  if (is_decimal(text_)) return std::strtod(text_.c_str(), nullptr);
  if (std::regex_match(text_, infinity))
    return text_[0] == '-' ? -HUGE_VAL : HUGE_VAL;
  if (std::regex_match(text_, nan)) return std::nan("");
  return std::nullopt;
}

std::optional<bool> Value::as_bool() const {
  if (kind_ != Kind::Scalar || quoted_) return std::nullopt;
  if (text_ == "true" || text_ == "True" || text_ == "TRUE") return true;
  if (text_ == "false" || text_ == "False" || text_ == "FALSE") return false;
  return std::nullopt;
}

const Value* Value::find(const std::string& key) const {
  for (const auto& e : entries_)
    if (e.key == key) return &e.value;
  return nullptr;
}

Value* Value::find(const std::string& key) {
  for (auto& e : entries_)
    if (e.key == key) return &e.value;
  return nullptr;
}

void Value::set(const std::string& key, Value v, SourceLocation key_location) {
  if (kind_ != Kind::Map) {
    *this = map(location_);
  }
  for (auto& e : entries_)
    if (e.key == key) {
      e.value = std::move(v);
      return;
    }
  if (!key_location.file) key_location = v.location();
  entries_.push_back(Entry{key, std::move(key_location), std::move(v)});
}

bool Value::erase(const std::string& key) {
  const auto it = std::find_if(entries_.begin(), entries_.end(),
                               [&](const Entry& e) { return e.key == key; });
  if (it == entries_.end()) return false;
  entries_.erase(it);
  return true;
}

namespace {

// A scalar as shown in a message: control characters escaped, long text cut (at a UTF-8
// character boundary), so that binary garbage or a huge scalar gives a readable line.
std::string shown_text(const std::string& text) {
  constexpr std::size_t kMaxShown = 60;
  std::size_t end = std::min(text.size(), kMaxShown);
  while (end < text.size() && end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80)
    --end;
  std::string out;
  for (std::size_t i = 0; i < end; ++i) {
    const unsigned char ch = static_cast<unsigned char>(text[i]);
    if (ch < 0x20 || ch == 0x7f) out += fmt::format("\\x{:02x}", ch);
    else out += static_cast<char>(ch);
  }
  if (end < text.size()) out += fmt::format("... ({} bytes)", text.size());
  return out;
}

}  // namespace

std::string Value::kind_name() const {
  switch (kind_) {
    case Kind::Null: return "null";
    case Kind::Scalar:
      return as_number() ? "a number" : fmt::format("the text '{}'", shown_text(text_));
    case Kind::Sequence: return "a list";
    case Kind::Map: return "a map";
  }
  return "?";
}

// ---- parsing -------------------------------------------------------------------------------

namespace {

// Alias expansion can blow a small file up exponentially ("billion laughs"): cap the tree.
// The largest real input, the CC17 airfoil table, has about 40 000 nodes.
constexpr std::size_t kMaxNodes = 1'000'000;


struct Converter {
  std::shared_ptr<const std::string> file;
  std::size_t nodes = 0;
  std::vector<Diagnostic> problems;

  SourceLocation at(const YAML::Mark& m) const {
    return SourceLocation{file, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0};
  }

  Value convert(const YAML::Node& n) {
    if (++nodes > kMaxNodes)
      throw InputError(Diagnostic{*file, 0, 0, "",
                                  fmt::format("document too large (more than {} nodes after "
                                              "expanding aliases)",
                                              kMaxNodes)});
    const SourceLocation loc = at(n.Mark());
    switch (n.Type()) {
      case YAML::NodeType::Undefined:
      case YAML::NodeType::Null: return Value::null(loc);
      case YAML::NodeType::Scalar: return Value::scalar(n.Scalar(), loc, n.Tag() == "!");
      case YAML::NodeType::Sequence: {
        Value v = Value::sequence(loc);
        for (const auto& item : n) v.push_back(convert(item));
        return v;
      }
      case YAML::NodeType::Map: {
        Value v = Value::map(loc);
        for (const auto& kv : n) {
          const SourceLocation kloc = at(kv.first.Mark());
          if (!kv.first.IsScalar()) {
            problems.push_back({*file, kloc.line, kloc.column, "", "map keys must be plain text"});
            continue;
          }
          const std::string key = kv.first.Scalar();
          if (v.find(key)) {
            problems.push_back(
                {*file, kloc.line, kloc.column, key, "duplicate key; each key may appear once"});
            continue;
          }
          v.entries().push_back(Value::Entry{key, kloc, convert(kv.second)});
        }
        return v;
      }
    }
    return Value::null(loc);
  }
};

}  // namespace

Value parse_yaml(const std::string& text, const std::string& origin) {
  Converter c;
  c.file = std::make_shared<const std::string>(origin);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    const SourceLocation loc = c.at(e.mark);
    throw InputError(Diagnostic{origin, loc.line, loc.column, "",
                                fmt::format("not valid YAML: nested too deeply (the limit is {} levels)",
                                            e.depth())});
  } catch (const YAML::Exception& e) {
    const SourceLocation loc = c.at(e.mark);
    throw InputError(Diagnostic{origin, loc.line, loc.column, "",
                                fmt::format("not valid YAML: {}", e.msg)});
  }
  Value v = c.convert(root);
  if (!c.problems.empty()) throw InputError(c.problems);
  if (v.is_null()) v.set_location(SourceLocation{c.file, 1, 1});
  return v;
}

std::string read_file(const std::string& path) {
  return read_file(path, std::numeric_limits<std::size_t>::max());
}

std::string read_file(const std::string& path, std::size_t max_bytes) {
  const auto too_large = [&] {
    return IoError(fmt::format("'{}' is too large to be a config, study or airfoil table "
                               "(more than {} MiB)",
                               path, max_bytes >> 20));
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(fmt::format("cannot open '{}': {}", path, std::strerror(errno)));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw IoError(fmt::format("cannot read '{}': {}", path, std::strerror(errno)));
  if (S_ISDIR(st.st_mode)) throw IoError(fmt::format("cannot read '{}': is a directory, not a file", path));
  // A regular file is read in one piece of its size (refused at once if too large), then to its
  // end in case it grew; a pipe or a device such as /dev/zero has no size and maybe no end: read
  // in blocks up to the limit.
  std::string text;
  const auto read_some = [&](char* into, std::size_t n) {
    for (;;) {
      const ssize_t got = ::read(fd, into, n);
      if (got >= 0) return static_cast<std::size_t>(got);
      if (errno != EINTR) throw IoError(fmt::format("cannot read '{}': {}", path, std::strerror(errno)));
    }
  };
  std::size_t used = 0;
  if (S_ISREG(st.st_mode)) {
    if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) throw too_large();
    text.resize(static_cast<std::size_t>(st.st_size));
    while (used < text.size()) {
      const std::size_t got = read_some(text.data() + used, text.size() - used);
      if (got == 0) break;  // shrank while read
      used += got;
    }
    text.resize(used);
  }
  char block[1 << 16];
  while (const std::size_t got = read_some(block, sizeof block)) {
    text.append(block, got);
    if (text.size() > max_bytes) throw too_large();
  }
  return text;
}

std::string read_input_text(const std::string& path) {
  std::string text;
  try {
    text = read_file(path, kMaxInputFileBytes);
  } catch (const IoError& e) {
    throw InputError(Diagnostic{path, 0, 0, "", e.what()});
  }
  if (text.find('\0') != std::string::npos)
    throw InputError(Diagnostic{path, 0, 0, "", "not a text file (contains NUL bytes)"});
  return text;
}

Value load_yaml_file(const std::string& path, std::string* text_read) {
  std::string text = read_input_text(path);
  Value v = parse_yaml(text, path);
  if (text_read) *text_read = std::move(text);
  return v;
}

// ---- output --------------------------------------------------------------------------------

std::string format_number(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  std::string s = fmt::format("{}", x);  // shortest round-trip
  const auto e = s.find('e');
  if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
  return s;
}

namespace {

bool plain_safe(const std::string& s) {
  if (s.empty()) return false;
  static const std::regex safe(R"([A-Za-z0-9_./+-][A-Za-z0-9_./+ -]*)");
  if (!std::regex_match(s, safe) || s.back() == ' ') return false;
  static const std::regex special(R"(null|Null|NULL|~|true|false|True|False|TRUE|FALSE|yes|no|on|off)");
  return !std::regex_match(s, special);
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const unsigned char ch : s) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (ch < 0x20) out += fmt::format("\\x{:02x}", ch);
        else out += static_cast<char>(ch);
    }
  }
  return out + "\"";
}

std::string scalar_yaml(const Value& v) {
  if (v.is_null()) return "null";
  if (!v.quoted() && v.as_number()) return v.text();
  if (!v.quoted() && v.as_bool()) return v.text();
  return plain_safe(v.text()) && !v.as_number() ? v.text() : quote(v.text());
}

bool all_scalars(const Value& v) {
  return std::all_of(v.items().begin(), v.items().end(),
                     [](const Value& x) { return x.is_scalar() || x.is_null() ||
                                                 (x.is_sequence() && all_scalars(x)); });
}

std::string flow(const Value& v) {
  if (!v.is_sequence()) return scalar_yaml(v);
  std::string s = "[";
  for (std::size_t i = 0; i < v.items().size(); ++i) s += (i ? ", " : "") + flow(v.items()[i]);
  return s + "]";
}

std::string key_yaml(const std::string& k) { return plain_safe(k) ? k : quote(k); }

void emit(const Value& v, int indent, std::string& out) {
  const std::string pad(indent, ' ');
  for (const auto& e : v.entries()) {
    const Value& x = e.value;
    if (x.is_map() && !x.entries().empty()) {
      out += pad + key_yaml(e.key) + ":\n";
      emit(x, indent + 2, out);
    } else if (x.is_map()) {
      out += pad + key_yaml(e.key) + ": {}\n";
    } else if (x.is_sequence() && (all_scalars(x) || x.items().empty())) {
      out += pad + key_yaml(e.key) + ": " + flow(x) + "\n";
    } else if (x.is_sequence()) {
      out += pad + key_yaml(e.key) + ":\n";
      for (const auto& item : x.items()) {
        if (item.is_map()) {
          std::string sub;
          emit(item, indent + 4, sub);
          sub.replace(indent, 2, "- ");  // first line of the item: "  - key: ..."
          out += sub;
        } else {
          out += pad + "  - " + flow(item) + "\n";
        }
      }
    } else {
      out += pad + key_yaml(e.key) + ": " + scalar_yaml(x) + "\n";
    }
  }
}

void canonical_into(const Value& v, std::string& out) {
  switch (v.kind()) {
    case Value::Kind::Null: out += "null"; return;
    case Value::Kind::Scalar:
      if (const auto x = v.as_number()) out += format_number(*x);
      else out += quote(v.text());
      return;
    case Value::Kind::Sequence:
      out += '[';
      for (std::size_t i = 0; i < v.items().size(); ++i) {
        if (i) out += ',';
        canonical_into(v.items()[i], out);
      }
      out += ']';
      return;
    case Value::Kind::Map: {
      std::vector<const Value::Entry*> sorted;
      for (const auto& e : v.entries()) sorted.push_back(&e);
      std::sort(sorted.begin(), sorted.end(),
                [](const auto* a, const auto* b) { return a->key < b->key; });
      out += '{';
      for (std::size_t i = 0; i < sorted.size(); ++i) {
        if (i) out += ',';
        out += quote(sorted[i]->key) + ':';
        canonical_into(sorted[i]->value, out);
      }
      out += '}';
      return;
    }
  }
}

}  // namespace

std::string to_yaml(const Value& v) {
  if (!v.is_map()) return flow(v) + "\n";
  std::string out;
  emit(v, 0, out);
  return out;
}

std::string canonical(const Value& v) {
  std::string out;
  canonical_into(v, out);
  return out;
}

// ---- layering ------------------------------------------------------------------------------

void deep_merge(Value& base, const Value& over) {
  if (!base.is_map() || !over.is_map()) {
    base = over;
    return;
  }
  for (const auto& e : over.entries()) {
    Value* existing = base.find(e.key);
    if (existing && existing->is_map() && e.value.is_map()) deep_merge(*existing, e.value);
    else base.set(e.key, e.value, e.key_location);
  }
}

namespace {
std::vector<std::string> split_path(const std::string& dotted) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream s(dotted);
  while (std::getline(s, part, '.')) parts.push_back(part);
  return parts;
}
}  // namespace

std::string key_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

const Value* find_path(const Value& root, const std::string& dotted) {
  const Value* v = &root;
  for (const auto& part : split_path(dotted)) {
    if (!v->is_map()) return nullptr;
    v = v->find(part);
    if (!v) return nullptr;
  }
  return v;
}

void set_path(Value& root, const std::string& dotted, Value v) {
  const auto parts = split_path(dotted);
  Value* node = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    Value* next = node->is_map() ? node->find(parts[i]) : nullptr;
    if (!next || !next->is_map()) {
      if (v.is_null()) return;  // removing something that is not there
      node->set(parts[i], Value::map(v.location()), v.location());
      next = node->find(parts[i]);
    }
    node = next;
  }
  if (v.is_null()) node->erase(parts.back());
  else node->set(parts.back(), std::move(v));
}

}  // namespace ccflutter::study
