// A small strict JSON reader (RFC 8259: objects, arrays, numbers, strings, true, false, null,
// plus the NaN / Infinity / -Infinity that Python's json module writes for a non-finite float)
// for the parameter files that `softgrip identify --out` writes. Every value remembers its
// line and column, so that a caller can report "file:line:col: key: what is wrong".
// Not for the real-time path: parsing allocates.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace softgrip::apps {

struct JsonValue {
  enum class Type { Null, Bool, Number, String, Array, Object };
  Type type = Type::Null;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<JsonValue> array;
  std::vector<std::pair<std::string, JsonValue>> object;  ///< in file order
  int line = 1, column = 1;                               ///< where the value starts

  /// The member `key` of an object, or nullptr.
  const JsonValue* find(const std::string& key) const;
  const char* typeName() const;
};

/// Thrown with "line:col: what" (the caller prefixes the file).
class JsonParseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// @throw JsonParseError on any syntax error, trailing text or a duplicate key.
JsonValue parseJson(const std::string& text);

/// The JSON document in the file at `path`; `what` names it in the errors ("the parameter
/// file"). @throw ConfigError "path: cannot read what" or "path:line:col: ... (not valid JSON)".
JsonValue readJsonFile(const std::string& path, const std::string& what);

}  // namespace softgrip::apps
