// Errors of the formula language: what went wrong and where, with a caret under the column.
#pragma once

#include <stdexcept>
#include <string>

namespace sc::expr {

class FormulaError : public std::runtime_error {
public:
  // column is 1-based; length >= 1 marks how many characters the caret line underlines.
  FormulaError(std::string message, int column, int length = 1)
      : std::runtime_error(message), m_column(column), m_length(length < 1 ? 1 : length) {}

  int column() const { return m_column; }
  int length() const { return m_length; }

  // "formula:1:COL: MESSAGE" on one line, then the formula and a caret line under it.
  std::string describe(const std::string& source) const;

private:
  int m_column;
  int m_length;
};

} // namespace sc::expr
