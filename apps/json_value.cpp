#include "json_value.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "config_error.hpp"

namespace softgrip::apps {

const JsonValue* JsonValue::find(const std::string& key) const {
  for (const auto& [k, v] : object)
    if (k == key) return &v;
  return nullptr;
}

const char* JsonValue::typeName() const {
  switch (type) {
    case Type::Null: return "null";
    case Type::Bool: return "a boolean";
    case Type::Number: return "a number";
    case Type::String: return "a string";
    case Type::Array: return "an array";
    default: return "an object";
  }
}

namespace {

// Recursive descent over the text, tracking line and column for the error messages.
class Parser {
 public:
  explicit Parser(const std::string& t) : t_(t) {}

  JsonValue document() {
    JsonValue v = value(0);
    skipSpace();
    if (i_ != t_.size()) fail("unexpected text after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    std::ostringstream os;
    os << line_ << ":" << col_ << ": " << why;
    throw JsonParseError(os.str());
  }
  bool atEnd() const { return i_ >= t_.size(); }
  char peek() const { return atEnd() ? '\0' : t_[i_]; }
  char next() {
    const char c = t_[i_++];
    if (c == '\n') ++line_, col_ = 1; else ++col_;
    return c;
  }
  void skipSpace() {
    while (!atEnd() && (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r')) next();
  }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    next();
  }
  void literal(const char* word) {
    for (const char* p = word; *p; ++p) {
      if (peek() != *p) fail(std::string("expected '") + word + "'");
      next();
    }
  }

  JsonValue value(int depth) {
    if (depth > 64) fail("nested too deeply");
    skipSpace();
    JsonValue v;
    v.line = line_, v.column = col_;
    if (atEnd()) fail("unexpected end of file, expected a value");
    const char c = peek();
    if (c == '{') objectInto(v, depth);
    else if (c == '[') arrayInto(v, depth);
    else if (c == '"') v.type = JsonValue::Type::String, v.string = str();
    else if (c == 't') literal("true"), v.type = JsonValue::Type::Bool, v.boolean = true;
    else if (c == 'f') literal("false"), v.type = JsonValue::Type::Bool;
    else if (c == 'n') literal("null");
    else if (c == 'N') literal("NaN"), v.type = JsonValue::Type::Number, v.number = NAN;
    else if (c == 'I') literal("Infinity"), v.type = JsonValue::Type::Number, v.number = INFINITY;
    else if (c == '-' && i_ + 1 < t_.size() && t_[i_ + 1] == 'I')
      literal("-Infinity"), v.type = JsonValue::Type::Number, v.number = -INFINITY;
    else if (c == '-' || (c >= '0' && c <= '9')) v.type = JsonValue::Type::Number, v.number = num();
    else fail(std::string("unexpected character '") + c + "'");
    return v;
  }

  void objectInto(JsonValue& v, int depth) {
    v.type = JsonValue::Type::Object;
    next();  // {
    skipSpace();
    if (peek() == '}') return (void)next();
    for (;;) {
      skipSpace();
      if (peek() != '"') fail("expected a string key");
      const int kl = line_, kc = col_;
      std::string key = str();
      if (v.find(key) != nullptr) {
        line_ = kl, col_ = kc;
        fail("duplicate key \"" + key + "\"");
      }
      skipSpace();
      expect(':');
      v.object.emplace_back(std::move(key), value(depth + 1));
      skipSpace();
      if (peek() == ',') { next(); continue; }
      expect('}');
      return;
    }
  }

  void arrayInto(JsonValue& v, int depth) {
    v.type = JsonValue::Type::Array;
    next();  // [
    skipSpace();
    if (peek() == ']') return (void)next();
    for (;;) {
      v.array.push_back(value(depth + 1));
      skipSpace();
      if (peek() == ',') { next(); continue; }
      expect(']');
      return;
    }
  }

  std::string str() {
    next();  // opening quote
    std::string out;
    for (;;) {
      if (atEnd()) fail("unterminated string");
      const char c = next();
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c != '\\') { out += c; continue; }
      if (atEnd()) fail("unterminated string");
      const char e = next();
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {  // keys and values here are ASCII; keep \uXXXX below 0x80, refuse others
          unsigned code = 0;
          for (int k = 0; k < 4; ++k) {
            const char h = atEnd() ? '\0' : next();
            code <<= 4;
            if (h >= '0' && h <= '9') code |= unsigned(h - '0');
            else if (h >= 'a' && h <= 'f') code |= unsigned(h - 'a' + 10);
            else if (h >= 'A' && h <= 'F') code |= unsigned(h - 'A' + 10);
            else fail("bad \\u escape");
          }
          if (code >= 0x80) out += '?'; else out += static_cast<char>(code);
          break;
        }
        default: fail(std::string("bad escape '\\") + e + "'");
      }
    }
  }

  double num() {
    const std::size_t start = i_;
    if (peek() == '-') next();
    if (peek() == '0') next();
    else if (peek() >= '1' && peek() <= '9') while (peek() >= '0' && peek() <= '9') next();
    else fail("bad number");
    if (peek() == '.') {
      next();
      if (!(peek() >= '0' && peek() <= '9')) fail("bad number: digits expected after '.'");
      while (peek() >= '0' && peek() <= '9') next();
    }
    if (peek() == 'e' || peek() == 'E') {
      next();
      if (peek() == '+' || peek() == '-') next();
      if (!(peek() >= '0' && peek() <= '9')) fail("bad number: digits expected in the exponent");
      while (peek() >= '0' && peek() <= '9') next();
    }
    const double v = std::strtod(t_.substr(start, i_ - start).c_str(), nullptr);
    if (!std::isfinite(v)) fail("number out of range");
    return v;
  }

  const std::string& t_;
  std::size_t i_ = 0;
  int line_ = 1, col_ = 1;
};

}  // namespace

JsonValue parseJson(const std::string& text) { return Parser(text).document(); }

JsonValue readJsonFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return parseJson(ss.str());
  } catch (const JsonParseError& e) {
    throw ConfigError(path + ":" + e.what() + " (not valid JSON)");
  }
}

}  // namespace softgrip::apps
