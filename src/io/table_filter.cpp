// `ccflutter table --where EXPR`: a small expression language over the columns of an outcome
// table (docs/OUTCOMES.md "Filter expressions"):
//
//   expr       := or_expr
//   or_expr    := and_expr ("or" and_expr)*
//   and_expr   := unary ("and" unary)*
//   unary      := "not" unary | "(" expr ")" | "missing" "(" column ")" | comparison
//   comparison := operand ("==" | "=" | "!=" | "<" | "<=" | ">" | ">=") operand
//   operand    := number | string | column
//   column     := [A-Za-z_][A-Za-z0-9_.]*  (not a keyword)  |  `any text but a backquote`
//   string     := '...' | "..."                number := decimal, optional exponent
//
// Numbers compare with numbers, texts with texts (lexicographically). A missing number (NaN,
// an event that does not occur) makes every comparison false except "!=", which is true.
#include <cctype>
#include <cmath>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "ccflutter/io/outcome_table.hpp"

namespace ccflutter::io {

namespace table_filter_impl {

using Kind = TableColumn::Kind;

struct Token {
  enum Type { Identifier, Number, String, Operator, LeftParen, RightParen, End } type;
  std::string text;
  double number = 0;
  std::size_t position;  // 0-based offset in the expression
};

[[noreturn]] void fail(const std::string& expression, std::size_t position, const std::string& what) {
  // The position is 1-based for the user; the expression is shown with a caret under it.
  const std::string message = fmt::format("at character {}: {}\n  {}\n  {}^", position + 1, what,
                                          expression, std::string(position, ' '));
  throw InputError(Diagnostic{"", 0, 0, "--where", message});
}

bool identifier_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool identifier_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
}

std::vector<Token> tokenize(const std::string& s) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    if (identifier_start(c)) {
      while (i < s.size() && identifier_char(s[i])) ++i;
      out.push_back({Token::Identifier, s.substr(start, i - start), 0, start});
    } else if (c == '`') {
      const auto end = s.find('`', i + 1);
      if (end == std::string::npos) fail(s, start, "a backquoted column name is not closed");
      out.push_back({Token::Identifier, s.substr(i + 1, end - i - 1), 0, start});
      out.back().number = 1;  // quoted: never a keyword
      i = end + 1;
    } else if (std::isdigit(static_cast<unsigned char>(c)) ||
               ((c == '.' || c == '-' || c == '+') && i + 1 < s.size() &&
                (std::isdigit(static_cast<unsigned char>(s[i + 1])) || s[i + 1] == '.'))) {
      const char* begin = s.c_str() + i;
      char* end = nullptr;
      const double x = std::strtod(begin, &end);
      if (end == begin) fail(s, start, "not a number");
      i += static_cast<std::size_t>(end - begin);
      if (i < s.size() && identifier_char(s[i])) fail(s, start, "not a number");
      out.push_back({Token::Number, s.substr(start, i - start), x, start});
    } else if (c == '\'' || c == '"') {
      const auto end = s.find(c, i + 1);
      if (end == std::string::npos) fail(s, start, "a quoted text is not closed");
      out.push_back({Token::String, s.substr(i + 1, end - i - 1), 0, start});
      i = end + 1;
    } else if (c == '(' || c == ')') {
      out.push_back({c == '(' ? Token::LeftParen : Token::RightParen, std::string(1, c), 0, start});
      ++i;
    } else if (c == '=' || c == '!' || c == '<' || c == '>') {
      std::string op(1, c);
      if (i + 1 < s.size() && s[i + 1] == '=') op += '=';
      if (op == "!") fail(s, start, "'!' must be '!='");
      out.push_back({Token::Operator, op == "=" ? "==" : op, 0, start});
      i += op.size();
    } else {
      fail(s, start, fmt::format("unexpected character '{}'", c));
    }
  }
  out.push_back({Token::End, "", 0, s.size()});
  return out;
}

/// A node evaluated per row.
struct Node {
  virtual ~Node() = default;
  virtual bool eval(std::size_t row) const = 0;
};
using NodePtr = std::unique_ptr<Node>;

struct Operand {
  const TableColumn* column = nullptr;  // else a literal
  bool text = false;
  double number = 0;
  std::string string;
  double number_at(std::size_t r) const { return column ? column->numbers[r] : number; }
  const std::string& text_at(std::size_t r) const { return column ? column->texts[r] : string; }
};

struct Compare : Node {
  Operand a, b;
  std::string op;
  bool eval(std::size_t r) const override {
    if (a.text) {
      const int c = a.text_at(r).compare(b.text_at(r));
      return op == "==" ? c == 0 : op == "!=" ? c != 0 : op == "<" ? c < 0 : op == "<=" ? c <= 0
                                                       : op == ">"  ? c > 0
                                                                    : c >= 0;
    }
    const double x = a.number_at(r), y = b.number_at(r);
    if (op == "==") return x == y;
    if (op == "!=") return !(x == y);
    if (op == "<") return x < y;
    if (op == "<=") return x <= y;
    if (op == ">") return x > y;
    return x >= y;
  }
};

struct Missing : Node {
  const TableColumn* column;
  bool eval(std::size_t r) const override {
    return column->kind == Kind::Text ? column->texts[r].empty() : std::isnan(column->numbers[r]);
  }
};

struct Not : Node {
  NodePtr inner;
  bool eval(std::size_t r) const override { return !inner->eval(r); }
};

struct Binary : Node {
  NodePtr a, b;
  bool conjunction;
  bool eval(std::size_t r) const override {
    return conjunction ? a->eval(r) && b->eval(r) : a->eval(r) || b->eval(r);
  }
};

bool keyword(const Token& t, const char* word) {
  return t.type == Token::Identifier && t.number == 0 && t.text == word;
}

class Parser {
 public:
  Parser(const std::string& expression, const OutcomeTable& table)
      : s_(expression), table_(table), tokens_(tokenize(expression)) {}

  NodePtr parse() {
    NodePtr n = or_expr();
    if (peek().type != Token::End) fail(s_, peek().position, "expected 'and', 'or' or the end");
    return n;
  }

 private:
  const Token& peek() const { return tokens_[at_]; }
  const Token& take() { return tokens_[at_++]; }

  NodePtr or_expr() {
    NodePtr n = and_expr();
    while (keyword(peek(), "or")) {
      take();
      auto b = std::make_unique<Binary>();
      b->a = std::move(n);
      b->b = and_expr();
      b->conjunction = false;
      n = std::move(b);
    }
    return n;
  }

  NodePtr and_expr() {
    NodePtr n = unary();
    while (keyword(peek(), "and")) {
      take();
      auto b = std::make_unique<Binary>();
      b->a = std::move(n);
      b->b = unary();
      b->conjunction = true;
      n = std::move(b);
    }
    return n;
  }

  NodePtr unary() {
    if (keyword(peek(), "not")) {
      take();
      auto n = std::make_unique<Not>();
      n->inner = unary();
      return n;
    }
    if (peek().type == Token::LeftParen) {
      take();
      NodePtr n = or_expr();
      expect(Token::RightParen, "expected ')'");
      return n;
    }
    if (keyword(peek(), "missing") && tokens_[at_ + 1].type == Token::LeftParen) {
      take();
      take();
      const Token& name = take();
      if (name.type != Token::Identifier) fail(s_, name.position, "expected a column name");
      auto n = std::make_unique<Missing>();
      n->column = column(name);
      expect(Token::RightParen, "expected ')'");
      return n;
    }
    return comparison();
  }

  NodePtr comparison() {
    const std::size_t start = peek().position;
    auto n = std::make_unique<Compare>();
    n->a = operand();
    const Token& op = take();
    if (op.type != Token::Operator)
      fail(s_, op.position, "expected a comparison (==, !=, <, <=, >, >=)");
    n->op = op.text;
    const std::size_t second = peek().position;
    n->b = operand();
    if (n->a.text != n->b.text)
      fail(s_, second,
           n->a.text ? "a text compares with a quoted text or a text column"
                     : "a number compares with a number or a numeric column");
    if (!n->a.column && !n->b.column) fail(s_, start, "compare a column, not two literals");
    return n;
  }

  Operand operand() {
    const Token& t = take();
    Operand o;
    switch (t.type) {
      case Token::Number: o.number = t.number; return o;
      case Token::String:
        o.text = true;
        o.string = t.text;
        return o;
      case Token::Identifier:
        if (t.number == 0 && (t.text == "and" || t.text == "or" || t.text == "not"))
          fail(s_, t.position, fmt::format("expected a column or a value, found '{}'", t.text));
        if (t.number == 0 && (t.text == "nan" || t.text == "inf")) {
          o.number = t.text == "nan" ? std::nan("") : HUGE_VAL;
          return o;
        }
        o.column = column(t);
        o.text = o.column->kind == Kind::Text;
        return o;
      default: fail(s_, t.position, "expected a column, a number or a quoted text");
    }
  }

  const TableColumn* column(const Token& t) {
    if (const TableColumn* c = table_.find(t.text)) return c;
    std::vector<std::string> names;
    for (const auto& c : table_.columns) names.push_back(c.name);
    fail(s_, t.position, fmt::format("no column '{}' in the {} table; columns: {}", t.text,
                                     table_.name, fmt::join(names, ", ")));
  }

  void expect(Token::Type type, const char* what) {
    if (peek().type != type) fail(s_, peek().position, what);
    take();
  }

  const std::string& s_;
  const OutcomeTable& table_;
  std::vector<Token> tokens_;
  std::size_t at_ = 0;
};

}  // namespace table_filter_impl

OutcomeTable filter_rows(const OutcomeTable& table, const std::string& where) {
  using namespace table_filter_impl;
  bool blank = true;
  for (char c : where) blank = blank && std::isspace(static_cast<unsigned char>(c));
  if (blank) return table;
  const NodePtr predicate = Parser(where, table).parse();
  OutcomeTable out;
  out.name = table.name;
  out.attributes = table.attributes;
  for (const auto& c : table.columns) out.columns.push_back({c.name, c.units, c.kind, {}, {}});
  for (std::size_t r = 0; r < table.rows(); ++r) {
    if (!predicate->eval(r)) continue;
    for (std::size_t k = 0; k < table.columns.size(); ++k) {
      const TableColumn& c = table.columns[k];
      if (c.kind == Kind::Text) out.columns[k].texts.push_back(c.texts[r]);
      else out.columns[k].numbers.push_back(c.numbers[r]);
    }
  }
  return out;
}

}  // namespace ccflutter::io
