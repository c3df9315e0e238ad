#include "core/surf_tokens.h"

#include "core/expr/expand.h"
#include "core/expr/parser.h"
#include "core/number_text.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <stdexcept>

namespace sc {

std::string termText(double v) {
  const std::string s = exactDecimal(v);
  return v < 0 ? "(" + s + ")" : s;
}

// Tokens of the script: numbers, "strings", names, punctuation (two-character operators as
// one); // and /* */ comments skipped.
std::string lineOf(std::string_view text, int line) {
  std::size_t start = 0;
  for (int l = 1; l < line; ++l) {
    start = text.find('\n', start);
    if (start == std::string_view::npos) return "";
    ++start;
  }
  const std::size_t end = text.find('\n', start);
  return std::string(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
}

std::vector<Token> tokenize(std::string_view s, const std::string& origin) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0, lineStart = 0;
  const auto at = [&](std::size_t k) { return k < s.size() ? s[k] : '\0'; };
  const auto column = [&](std::size_t k) { return static_cast<int>(k - lineStart) + 1; };
  const auto error = [&](int l, std::size_t k, const std::string& what) {
    return SurfScriptError(origin, l, l == line ? column(k) : 0, what, lineOf(s, l));
  };
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      lineStart = i + 1;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '/' && at(i + 1) == '/') {
      while (i < s.size() && s[i] != '\n') ++i;
    } else if (c == '/' && at(i + 1) == '*') {
      const int start = line;
      const int openedColumn = column(i);
      i += 2;
      while (i < s.size() && !(s[i] == '*' && at(i + 1) == '/'))
        if (s[i++] == '\n') {
          ++line;
          lineStart = i;
        }
      if (i >= s.size()) throw SurfScriptError(origin, start, openedColumn, "a /* comment is not closed", lineOf(s, start));
      i += 2;
    } else if (std::isdigit(static_cast<unsigned char>(c)) || (c == '.' && std::isdigit(static_cast<unsigned char>(at(i + 1))))) {
      std::size_t j = i;
      while (std::isdigit(static_cast<unsigned char>(at(j))) || at(j) == '.') ++j;
      if ((at(j) == 'e' || at(j) == 'E') &&
          (std::isdigit(static_cast<unsigned char>(at(j + 1))) ||
           ((at(j + 1) == '-' || at(j + 1) == '+') && std::isdigit(static_cast<unsigned char>(at(j + 2)))))) {
        j += 2;
        while (std::isdigit(static_cast<unsigned char>(at(j)))) ++j;
      }
      const std::string text(s.substr(i, j - i));
      Token t{Token::Number, text, 0.0, line, column(i)};
      char* end = nullptr;
      t.number = std::strtod(text.c_str(), &end);
      if (end != text.c_str() + text.size() || !std::isfinite(t.number))
        throw error(line, i, "'" + text + "' is not a number");
      out.push_back(t);
      i = j;
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      while (std::isalnum(static_cast<unsigned char>(at(j))) || at(j) == '_') ++j;
      out.push_back({Token::Name, std::string(s.substr(i, j - i)), 0.0, line, column(i)});
      i = j;
    } else if (c == '"') {
      std::size_t j = i + 1;
      while (j < s.size() && s[j] != '"' && s[j] != '\n') ++j;
      if (at(j) != '"') throw error(line, i, "a string is not closed on its line");
      out.push_back({Token::String, std::string(s.substr(i + 1, j - i - 1)), 0.0, line, column(i)});
      i = j + 1;
    } else {
      const std::string two(s.substr(i, 2));
      const bool pair = two == "==" || two == "!=" || two == "<=" || two == ">=" || two == "&&" || two == "||";
      const std::string text = pair ? two : std::string(1, c);
      if (!pair && std::string("=+-*/^(),;:<>!{}").find(c) == std::string::npos)
        throw error(line, i, std::string("unexpected character '") + c + "'");
      out.push_back({Token::Punct, text, 0.0, line, column(i)});
      i += text.size();
    }
  }
  out.push_back({Token::End, "", 0.0, line, column(i)});
  return out;
}


// The rotation by `angle` about axis a (0 x, 1 y, 2 z), right-handed.
glm::dmat3 surfRotation(int a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  glm::dmat3 r(1.0);
  const int i = (a + 1) % 3, j = (a + 2) % 3;
  r[i][i] = c; // glm: r[column][row]
  r[j][j] = c;
  r[i][j] = s;
  r[j][i] = -s;
  return r;
}

// f(A x + b) as formula text: x, y, z of f replaced at once.
std::string substitutedAffine(const std::string& f, const glm::dmat3& a, const glm::dvec3& b) {
  if (a == glm::dmat3(1.0) && b == glm::dvec3(0.0)) return f;
  std::string row[3];
  for (int r = 0; r < 3; ++r) {
    row[r] = "(" + exactDecimal(b[r]);
    for (int c = 0; c < 3; ++c)
      if (a[c][r] != 0.0) row[r] += "+" + termText(a[c][r]) + "*" + std::string(1, "xyz"[c]);
    row[r] += ")";
  }
  std::string out;
  for (std::size_t i = 0; i < f.size();) {
    const char ch = f[i];
    const bool alone = (i == 0 || !(std::isalnum(static_cast<unsigned char>(f[i - 1])) || f[i - 1] == '_')) &&
                       (i + 1 >= f.size() || !(std::isalnum(static_cast<unsigned char>(f[i + 1])) || f[i + 1] == '_'));
    if ((ch == 'x' || ch == 'y' || ch == 'z') && alone) out += row[ch - 'x'];
    else out += ch;
    ++i;
  }
  return out;
}

namespace {

// f's monomials (core/expr/expand.h), in key order so that the same f always gives the same text.
std::map<std::uint32_t, expr::Monomial> monomials(const std::string& f, const char* what) {
  expr::ExpansionResult expansion;
  try {
    expansion = expr::expandDegree(expr::parse(f), expr::kBatchExpansionBudget);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string(what) + ": " + e.what());
  }
  if (!expansion.complete) throw std::invalid_argument(std::string(what) + ": the polynomial is too large to expand");
  return {expansion.terms.begin(), expansion.terms.end()};
}

// c x^i y^j z^k summed as formula text; "0" for none.
void appendMonomial(std::string& out, double c, const int e[3]) {
  out += (out.empty() ? "" : "+") + termText(c);
  for (int k = 0; k < 3; ++k)
    if (e[k] > 0) out += "*" + std::string(1, "xyz"[k]) + (e[k] > 1 ? "^" + std::to_string(e[k]) : "");
}

void exponents(std::uint32_t key, int e[3]) {
  e[0] = static_cast<int>(key & 1023u);
  e[1] = static_cast<int>(key >> 10 & 1023u);
  e[2] = static_cast<int>(key >> 20 & 1023u);
}

} // namespace

// ∂f/∂v term by term over f's expansion: c x^i y^j z^k -> c e x^.. (e the exponent of v, one less).
std::string derivativeText(const std::string& f, int variable) {
  std::string out;
  for (const auto& [key, term] : monomials(f, "diff")) {
    int e[3];
    exponents(key, e);
    if (e[variable] == 0 || term.coefficient == 0.0) continue;
    const double c = term.coefficient * e[variable];
    --e[variable];
    appendMonomial(out, c, e);
  }
  return out.empty() ? "0" : out;
}

std::string compactText(const std::string& f) {
  if (f.size() < kCompactFrom) return f;
  std::string out;
  try {
    for (const auto& [key, term] : monomials(f, "expand")) {
      int e[3];
      exponents(key, e);
      appendMonomial(out, term.coefficient, e);
    }
  } catch (const std::invalid_argument&) {
    return f; // as written, where it cannot be expanded
  }
  return out.empty() || 4 * out.size() > f.size() ? f : out;
}

} // namespace sc
