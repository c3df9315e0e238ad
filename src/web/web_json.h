// The page's answers as JSON: a small writer of objects and arrays (strings escaped, numbers
// with every digit a double needs, exactDecimal), enough for what the module returns; the
// page parses them with JSON.parse.
#pragma once

#include "core/number_text.h"

#include <cstdio>
#include <string>

namespace sc::web {

class Json {
public:
  Json() = default;
  static Json array() {
    Json j;
    j.m_open = '[';
    j.m_close = ']';
    return j;
  }
  Json& put(const std::string& key, const std::string& v) { return field(key, quote(v)); }
  Json& put(const std::string& key, const char* v) { return field(key, quote(v)); }
  Json& put(const std::string& key, bool v) { return field(key, v ? "true" : "false"); }
  Json& put(const std::string& key, int v) { return field(key, std::to_string(v)); }
  Json& put(const std::string& key, long long v) { return field(key, std::to_string(v)); }
  Json& put(const std::string& key, double v) { return field(key, number(v)); }
  Json& put(const std::string& key, const Json& v) { return field(key, v.str()); }
  Json& push(const Json& v) { return item(v.str()); }
  std::string str() const { return m_open + m_body + m_close; }

  static std::string quote(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
      if (c == '"' || c == '\\') {
        out += '\\';
        out += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
        out += buf;
      } else {
        out += c;
      }
    }
    return out + "\"";
  }

private:
  // JSON has no inf or nan: null.
  static std::string number(double v) { return v == v && v - v == 0.0 ? exactDecimal(v) : "null"; }
  Json& field(const std::string& key, const std::string& value) { return item(quote(key) + ": " + value); }
  Json& item(const std::string& text) {
    if (!m_body.empty()) m_body += ", ";
    m_body += text;
    return *this;
  }
  char m_open = '{', m_close = '}';
  std::string m_body;
};

} // namespace sc::web
