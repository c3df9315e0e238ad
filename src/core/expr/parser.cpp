#include "core/expr/parser.h"

#include "core/portable.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>

namespace sc::expr {

const char* functionName(Function f) {
  switch (f) {
  case Function::Sqrt: return "sqrt";
  case Function::Sin: return "sin";
  case Function::Cos: return "cos";
  case Function::Tan: return "tan";
  case Function::Exp: return "exp";
  case Function::Log: return "log";
  case Function::Abs: return "abs";
  }
  return "?";
}

std::string FormulaError::describe(const std::string& source) const {
  std::string out = "formula:1:" + std::to_string(m_column) + ": " + what() + "\n  ";
  // A long formula is shown around the column, cut with "…" (a 1 MB formula is not echoed).
  constexpr std::size_t kBefore = 60, kAfter = 60;
  const std::size_t at = static_cast<std::size_t>(m_column - 1);
  const std::size_t begin = at > kBefore ? at - kBefore : 0;
  const std::size_t end = std::min(source.size(), at + static_cast<std::size_t>(m_length) + kAfter);
  std::size_t caret = at - begin + 2;
  if (begin > 0) {
    out += "… ";
    caret += 2; // "…" is one column wide
  }
  // One column a character: tabs and newlines as spaces, other control characters as '?'.
  for (std::size_t i = begin; i < end; ++i) {
    const auto c = static_cast<unsigned char>(source[i]);
    out += c == '\t' || c == '\n' || c == '\r' ? ' ' : (c < 0x20 || c == 0x7f ? '?' : static_cast<char>(c));
  }
  if (end < source.size()) out += " …";
  out += "\n" + std::string(caret, ' ');
  out += std::string(std::min(static_cast<std::size_t>(m_length), end > at ? end - at : 1), '^');
  return out;
}

namespace {

enum class TokenKind { Number, Identifier, Operator, End };

struct Token {
  TokenKind kind = TokenKind::End;
  std::string_view text;
  double number = 0.0;
  int column = 1;
};

bool isIdentStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool isIdentChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool isDigit(char c) { return c >= '0' && c <= '9'; }

class Lexer {
public:
  explicit Lexer(std::string_view s) : m_s(s) {}

  Token next() {
    skipSpaceAndComments();
    Token t;
    t.column = static_cast<int>(m_pos) + 1;
    if (m_pos >= m_s.size()) return t;
    const char c = m_s[m_pos];
    if (isDigit(c) || (c == '.' && m_pos + 1 < m_s.size() && isDigit(m_s[m_pos + 1]))) return number(t);
    if (isIdentStart(c)) {
      std::size_t end = m_pos;
      while (end < m_s.size() && isIdentChar(m_s[end])) ++end;
      t.kind = TokenKind::Identifier;
      t.text = m_s.substr(m_pos, end - m_pos);
      m_pos = end;
      return t;
    }
    if (std::string_view("+-*/^()").find(c) != std::string_view::npos) {
      t.kind = TokenKind::Operator;
      t.text = m_s.substr(m_pos, 1);
      ++m_pos;
      if (c == '*' && m_pos < m_s.size() && m_s[m_pos] == '*')
        throw FormulaError("'**' is not an operator; write powers with '^' (x^2)", t.column, 2);
      return t;
    }
    if (static_cast<unsigned char>(c) >= 0x80)
      throw FormulaError("non-ASCII character; use ASCII operators (x^2, *, -) and names", t.column);
    throw FormulaError(std::string("unexpected character '") + c + "'", t.column);
  }

private:
  void skipSpaceAndComments() {
    while (m_pos < m_s.size()) {
      const char c = m_s[m_pos];
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++m_pos;
      } else if (c == '/' && m_pos + 1 < m_s.size() && m_s[m_pos + 1] == '*') {
        const std::size_t end = m_s.find("*/", m_pos + 2);
        if (end == std::string_view::npos)
          throw FormulaError("unterminated comment: close it with */", static_cast<int>(m_pos) + 1, 2);
        m_pos = end + 2;
      } else {
        return;
      }
    }
  }

  // number := digits ['.' digits] [('e'|'E') ['+'|'-'] digits] | '.' digits ...
  // An 'e' not followed by an exponent ends the number, so "2e" reads as 2 followed by the
  // parameter e (and then fails for the missing operator), keeping 'e' free as a name.
  Token number(Token t) {
    std::size_t end = m_pos;
    while (end < m_s.size() && isDigit(m_s[end])) ++end;
    if (end < m_s.size() && m_s[end] == '.') {
      ++end;
      while (end < m_s.size() && isDigit(m_s[end])) ++end;
    }
    if (end < m_s.size() && (m_s[end] == 'e' || m_s[end] == 'E')) {
      std::size_t e = end + 1;
      if (e < m_s.size() && (m_s[e] == '+' || m_s[e] == '-')) ++e;
      if (e < m_s.size() && isDigit(m_s[e])) {
        while (e < m_s.size() && isDigit(m_s[e])) ++e;
        end = e;
      }
    }
    t.kind = TokenKind::Number;
    t.text = m_s.substr(m_pos, end - m_pos);
    const auto res = parseDouble(t.text.data(), t.text.data() + t.text.size(), t.number);
    if (res.ec == std::errc::result_out_of_range || !std::isfinite(t.number))
      throw FormulaError("number out of range of double precision", t.column, static_cast<int>(t.text.size()));
    if (res.ec != std::errc()) throw FormulaError("malformed number", t.column, static_cast<int>(t.text.size()));
    m_pos = end;
    return t;
  }

  std::string_view m_s;
  std::size_t m_pos = 0;
};

bool lookupFunction(std::string_view name, Function& f) {
  static constexpr std::pair<std::string_view, Function> kTable[] = {
      {"sqrt", Function::Sqrt}, {"sin", Function::Sin}, {"cos", Function::Cos}, {"tan", Function::Tan},
      {"exp", Function::Exp},   {"log", Function::Log}, {"abs", Function::Abs},
  };
  for (const auto& [n, fn] : kTable)
    if (n == name) {
      f = fn;
      return true;
    }
  return false;
}

class Parser {
public:
  explicit Parser(std::string_view s) : m_lexer(s) {
    m_tree.source = std::string(s);
    advance();
  }

  Tree run() {
    if (m_tok.kind == TokenKind::End) throw FormulaError("empty formula: type a polynomial in x, y, z", 1);
    m_tree.root = expr();
    if (m_tok.kind != TokenKind::End) {
      if (m_tok.text == ")") throw FormulaError("unbalanced ')': no '(' to close", m_tok.column);
      throw FormulaError("expected an operator before '" + std::string(m_tok.text) + "'", m_tok.column,
                         static_cast<int>(m_tok.text.size()));
    }
    return std::move(m_tree);
  }

private:
  void advance() { m_tok = m_lexer.next(); }
  bool isOp(char c) const { return m_tok.kind == TokenKind::Operator && m_tok.text[0] == c; }

  std::int32_t add(Node n) {
    m_tree.nodes.push_back(std::move(n));
    return static_cast<std::int32_t>(m_tree.nodes.size() - 1);
  }
  const Node& at(std::int32_t i) const { return m_tree[i]; }

  std::int32_t binary(NodeKind kind, std::int32_t l, std::int32_t r, int column) {
    Node n;
    n.kind = kind;
    n.lhs = l;
    n.rhs = r;
    n.column = column;
    n.spanBegin = at(l).spanBegin;
    n.spanEnd = at(r).spanEnd;
    return add(std::move(n));
  }

  struct DepthGuard {
    explicit DepthGuard(Parser& p) : m_p(p) {
      if (++m_p.m_depth > kMaxNesting)
        throw FormulaError("formula nested too deeply: parentheses and signs more than " +
                               std::to_string(kMaxNesting) + " levels deep (a parenthesis counts 2): simplify it",
                           m_p.m_tok.column);
    }
    ~DepthGuard() { --m_p.m_depth; }
    Parser& m_p;
  };

  std::int32_t expr() {
    DepthGuard guard(*this);
    std::int32_t l = term();
    while (isOp('+') || isOp('-')) {
      const NodeKind k = isOp('+') ? NodeKind::Add : NodeKind::Sub;
      const int col = m_tok.column;
      advance();
      l = binary(k, l, operand(&Parser::term), col);
    }
    return l;
  }

  std::int32_t term() {
    std::int32_t l = unary();
    while (isOp('*') || isOp('/')) {
      const NodeKind k = isOp('*') ? NodeKind::Mul : NodeKind::Div;
      const int col = m_tok.column;
      advance();
      l = binary(k, l, operand(&Parser::unary), col);
    }
    return l;
  }

  std::int32_t unary() {
    DepthGuard guard(*this);
    if (isOp('-') || isOp('+')) {
      const bool neg = isOp('-');
      const int col = m_tok.column;
      advance();
      const std::int32_t a = operand(&Parser::unary);
      if (!neg) return a;
      Node n;
      n.kind = NodeKind::Negate;
      n.lhs = a;
      n.column = col;
      n.spanBegin = col;
      n.spanEnd = at(a).spanEnd;
      return add(std::move(n));
    }
    return power();
  }

  std::int32_t power() {
    const std::int32_t base = primary();
    if (!isOp('^')) return base;
    const int col = m_tok.column;
    advance();
    return binary(NodeKind::Pow, base, operand(&Parser::unary), col);
  }

  // An operand is required here: give the trailing-operator error at the missing spot.
  std::int32_t operand(std::int32_t (Parser::*rule)()) {
    if (m_tok.kind == TokenKind::End) throw FormulaError("missing operand at the end of the formula", m_tok.column);
    if (m_tok.kind == TokenKind::Operator &&
        (m_tok.text == ")" || m_tok.text == "*" || m_tok.text == "/" || m_tok.text == "^"))
      throw FormulaError("missing operand before '" + std::string(m_tok.text) + "'", m_tok.column);
    return (this->*rule)();
  }

  std::int32_t primary() {
    const Token t = m_tok;
    if (t.kind == TokenKind::End) throw FormulaError("missing operand at the end of the formula", t.column);
    if (t.kind == TokenKind::Number) {
      advance();
      return leaf(NodeKind::Number, t, t.number);
    }
    if (t.kind == TokenKind::Identifier) {
      advance();
      if (isOp('(')) return call(t);
      return identifier(t);
    }
    if (t.text == "(") {
      advance();
      if (isOp(')')) throw FormulaError("empty parentheses", t.column, 2);
      const std::int32_t inner = expr();
      if (!isOp(')')) {
        if (m_tok.kind == TokenKind::End) throw FormulaError("unbalanced '(': missing ')'", t.column);
        throw FormulaError("expected ')' or an operator before '" + std::string(m_tok.text) + "'", m_tok.column,
                           static_cast<int>(m_tok.text.size()));
      }
      m_tree.nodes[static_cast<std::size_t>(inner)].spanBegin = t.column;
      m_tree.nodes[static_cast<std::size_t>(inner)].spanEnd = m_tok.column + 1;
      advance();
      return inner;
    }
    if (t.text == ")") throw FormulaError("unbalanced ')': no '(' to close", t.column);
    throw FormulaError("missing operand before '" + std::string(t.text) + "'", t.column);
  }

  std::int32_t leaf(NodeKind kind, const Token& t, double value) {
    Node n;
    n.kind = kind;
    n.value = value;
    n.column = t.column;
    n.length = static_cast<int>(t.text.size());
    n.spanBegin = t.column;
    n.spanEnd = t.column + n.length;
    n.name = std::string(t.text);
    return add(std::move(n));
  }

  std::int32_t identifier(const Token& t) {
    if (t.text == "x" || t.text == "y" || t.text == "z") {
      const std::int32_t i = leaf(NodeKind::Variable, t, 0.0);
      m_tree.nodes[static_cast<std::size_t>(i)].variable = t.text[0] - 'x';
      return i;
    }
    if (t.text == "pi" || t.text == "PI") return leaf(NodeKind::Constant, t, std::numbers::pi);
    if (t.text == "phi") return leaf(NodeKind::Constant, t, std::numbers::phi);
    Function f;
    if (lookupFunction(t.text, f))
      throw FormulaError("function '" + std::string(t.text) + "' needs an argument in parentheses", t.column,
                         static_cast<int>(t.text.size()));
    return leaf(NodeKind::Parameter, t, 0.0);
  }

  std::int32_t call(const Token& name) {
    Function f;
    if (!lookupFunction(name.text, f))
      throw FormulaError("unknown function '" + std::string(name.text) + "' (known: sqrt sin cos tan exp log abs)",
                         name.column, static_cast<int>(name.text.size()));
    const int open = m_tok.column;
    advance();
    if (isOp(')')) throw FormulaError("function '" + std::string(name.text) + "' needs an argument", open, 2);
    const std::int32_t arg = expr();
    if (!isOp(')')) {
      if (m_tok.kind == TokenKind::End) throw FormulaError("unbalanced '(': missing ')'", open);
      throw FormulaError("expected ')' before '" + std::string(m_tok.text) + "'", m_tok.column);
    }
    const int close = m_tok.column;
    advance();
    Node n;
    n.kind = NodeKind::Call;
    n.function = f;
    n.lhs = arg;
    n.name = std::string(name.text);
    n.column = name.column;
    n.length = static_cast<int>(name.text.size());
    n.spanBegin = name.column;
    n.spanEnd = close + 1;
    return add(std::move(n));
  }

  Lexer m_lexer;
  Token m_tok;
  Tree m_tree;
  int m_depth = 0;
};

} // namespace

Tree parse(std::string_view source) {
  if (source.size() > kMaxFormulaLength)
    throw FormulaError("formula longer than " + std::to_string(kMaxFormulaLength) + " characters", 1);
  return Parser(source).run();
}

} // namespace sc::expr
