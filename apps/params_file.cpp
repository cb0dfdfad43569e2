#include "params_file.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "json_value.hpp"

namespace softgrip::apps {

namespace {

[[noreturn]] void fail(const std::string& file, const JsonValue* at, const std::string& key,
                       const std::string& why) {
  std::ostringstream os;
  os << file;
  if (at != nullptr) os << ":" << at->line << ":" << at->column;
  os << ": " << key << ": " << why;
  throw ConfigError(os.str());
}

// Two numbers (one per segment). finite: refuse NaN and infinities (model parameters); a
// standard error may be non-finite, which means "unknown".
Vec2 pairOf(const std::string& file, const JsonValue& v, const std::string& key, bool finite) {
  if (v.type != JsonValue::Type::Array)
    fail(file, &v, key, std::string("expected an array of 2 numbers, got ") + v.typeName());
  if (v.array.size() != 2)
    fail(file, &v, key, "expected 2 numbers (one per segment; softgrip-rig drives a two-segment "
                        "finger), got " + std::to_string(v.array.size()));
  Vec2 out;
  for (int i = 0; i < 2; ++i) {
    const JsonValue& e = v.array[static_cast<std::size_t>(i)];
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (e.type == JsonValue::Type::Null && !finite) { out[i] = NAN; continue; }
    if (e.type != JsonValue::Type::Number) fail(file, &e, k, std::string("expected a number, got ") + e.typeName());
    if (finite && !std::isfinite(e.number)) fail(file, &e, k, "must be finite");
    out[i] = e.number;
  }
  return out;
}

const JsonValue& required(const std::string& file, const JsonValue& obj, const std::string& key) {
  const JsonValue* v = obj.find(key);
  if (v == nullptr) fail(file, nullptr, key, "missing (required)");
  return *v;
}

}  // namespace

IdentifiedParams loadIdentifiedParams(const std::string& path) {
  const JsonValue root = readJsonFile(path, "the parameter file");
  if (root.type != JsonValue::Type::Object)
    fail(path, &root, "(top level)", std::string("expected an object of parameters, got ") + root.typeName());
  static const std::set<std::string> known = {"lengths", "masses", "stiffness", "damping", "alpha",
                                              "gravity", "std_errors", "identification", "units",
                                              "validation"};
  for (const auto& [k, v] : root.object)
    if (known.count(k) == 0)
      fail(path, &v, k, "unknown key; expected some of lengths, masses, stiffness, damping, alpha, "
                        "gravity, std_errors, identification, units, validation");

  IdentifiedParams p;
  p.source = path;
  const Vec2 L = pairOf(path, required(path, root, "lengths"), "lengths", true);
  const Vec2 mu = pairOf(path, required(path, root, "masses"), "masses", true);
  const Vec2 K = pairOf(path, required(path, root, "stiffness"), "stiffness", true);
  const Vec2 D = pairOf(path, required(path, root, "damping"), "damping", true);
  const Vec2 a = pairOf(path, required(path, root, "alpha"), "alpha", true);
  const JsonValue* g = root.find("gravity");
  const Vec2 grav = g != nullptr ? pairOf(path, *g, "gravity", true) : Vec2(0.0, 9.81);
  try {
    p.model = FingerModelT<2>(L, mu, K, D, a, grav);
  } catch (const std::invalid_argument& e) {  // InvalidParameter names the parameter
    throw ConfigError(path + ": " + e.what());
  }
  if (const JsonValue* se = root.find("std_errors")) {
    if (se->type != JsonValue::Type::Object)
      fail(path, se, "std_errors", std::string("expected an object, got ") + se->typeName());
    for (const auto& [k, v] : se->object) {
      if (k != "masses" && k != "stiffness" && k != "damping" && k != "alpha")
        fail(path, &v, "std_errors." + k, "unknown key; expected some of masses, stiffness, damping, alpha");
      const Vec2 s = pairOf(path, v, "std_errors." + k, false);
      for (int i = 0; i < 2; ++i)
        if (std::isfinite(s[i]) && s[i] < 0.0)
          fail(path, &v, "std_errors." + k + "[" + std::to_string(i) + "]", "must be >= 0");
      const int block = k == "masses" ? 0 : k == "stiffness" ? 1 : k == "damping" ? 2 : -1;
      if (block >= 0) p.theta_std.segment<2>(2 * block) = s;  // alpha is not adapted
    }
  }
  return p;
}

}  // namespace softgrip::apps
