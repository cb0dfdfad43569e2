// One table of settings (docs/architecture.md, "A new setting"): a settings struct declares
// each field once -- dotted name, unit, bounds, kind, one line of doc, and how to reach it in
// the struct -- and every reader and writer walks that declaration: the apps' TOML reader
// (apps/settings_toml.hpp), the Python dict reader and writer (bindings/settings_dict.hpp),
// the table softgrip._core exports to the sweep and the generated docs' key tables
// (scripts/gen_settings_docs.py). Defaults are the struct's member initialisers, read from S{}.
//
// Nested tables (an obstacle inside the virtual rig's settings) are flattened: their fields
// appear in the outer table under "group.field", and the group itself is listed so readers
// know that "group" is a table.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace softgrip::settings {

using Vec2 = Eigen::Vector2d;
using Vec2List = std::vector<Vec2, Eigen::aligned_allocator<Vec2>>;

/// What a field holds. Vector: a list of numbers (a single number is a list of one);
/// Vec2List: a list of [x, y] pairs; Unsigned: a 64-bit seed.
enum class Kind { Number, Integer, Unsigned, Bool, Choice, Vec2, Vector, Vec2List };

inline const char* kindName(Kind k) {
  switch (k) {
    case Kind::Number: return "number";
    case Kind::Integer: return "integer";
    case Kind::Unsigned: return "unsigned";
    case Kind::Bool: return "bool";
    case Kind::Choice: return "choice";
    case Kind::Vec2: return "vec2";
    case Kind::Vector: return "vector";
    case Kind::Vec2List: return "vec2_list";
  }
  return "?";
}

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The values a number (or each entry of a vector) may take: finite, and within [lo, hi],
/// either end open or infinite (no bound).
struct Bounds {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;

  bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    return hi_open ? v < hi : v <= hi;
  }
  bool aboveHigh(double v) const { return hi_open ? v >= hi : v > hi; }
};

inline Bounds anyFinite() { return {}; }
inline Bounds positive() { return {0.0, kInf, true, false}; }
inline Bounds nonNegative() { return {0.0, kInf, false, false}; }
inline Bounds closed(double lo, double hi) { return {lo, hi, false, false}; }
/// [lo, hi)
inline Bounds halfOpen(double lo, double hi) { return {lo, hi, false, true}; }

inline std::string formatNumber(double v) {
  std::ostringstream os;
  os.precision(15);
  os << v;
  return os.str();
}

inline std::string withUnit(const std::string& text, const std::string& unit) {
  return unit.empty() ? text : text + " " + unit;
}

template <class S>
struct Field {
  std::string name;  ///< dotted: "camera.rate"
  Kind kind = Kind::Number;
  std::string unit;  ///< "" for none
  Bounds bounds;
  std::string doc;   ///< one line
  std::vector<std::string> choices;  ///< Kind::Choice: the accepted strings, index = value
  /// A number at or above this means "never" (Python: None; TOML: leave the key out).
  std::optional<double> none_at;
  /// What None reads as in a dict (none_at's value when that is set).
  std::optional<double> none_reads_as;
  /// The number written to dicts, when it is not the stored one (an "automatic" 0 written as
  /// the value in use).
  std::function<double(const S&)> written;
  bool per_segment = false;  ///< a Vector with one entry per chamber/segment
  /// +infinity is a value too ("none": a rate limit of infinity is no limit).
  bool infinity_ok = false;
  /// How a config file spells it when that differs (the rig's TOML: "valve_lag_ms"): its key
  /// (the leaf), unit, and the factor that turns the file's number into the stored one.
  std::string file_key, file_unit;
  double file_scale = 1.0;
  /// Set by the program that hosts the struct (the rig sets p_max from its segments), with the
  /// reason; a config file may not set it ("" : it may).
  std::string host_sets;
  bool as_written = false;  ///< a field of asWritten(): name, unit, bounds in the file's form
  std::size_t max_entries = 0;  ///< a Vector of at most this many entries (0: any)

  // How to reach the value; only the member of the field's kind is set.
  std::function<double&(S&)> number;
  std::function<std::int64_t(const S&)> get_int;
  std::function<void(S&, std::int64_t)> set_int;
  std::function<std::uint64_t&(S&)> unsigned_int;
  std::function<bool&(S&)> flag;
  std::function<int(const S&)> get_choice;
  std::function<void(S&, int)> set_choice;
  std::function<Vec2&(S&)> vec2;
  std::function<std::vector<double>(const S&)> get_vector;
  std::function<void(S&, const std::vector<double>&)> set_vector;
  std::function<Vec2List&(S&)> vec2_list;
  /// Bounds hold (validate()) only while this is true, e.g. while its group is enabled;
  /// empty: always. Readers check every value they are given.
  std::function<bool(const S&)> active;

  Field& perSegment() { per_segment = true; return *this; }
  Field& noneAt(double v) { none_at = v, none_reads_as = v; return *this; }
  Field& noneReadsAs(double v) { none_reads_as = v; return *this; }
  Field& writtenAs(std::function<double(const S&)> w) { written = std::move(w); return *this; }
  Field& orInfinity() { infinity_ok = true; return *this; }
  /// A config file writes it as `key` in `unit`; stored = written * scale.
  Field& inFile(std::string key, std::string unit, double scale) {
    file_key = std::move(key), file_unit = std::move(unit), file_scale = scale;
    return *this;
  }
  Field& setByHost(std::string why) { host_sets = std::move(why); return *this; }
  Field& atMost(std::size_t entries) { max_entries = entries; return *this; }

  double& numberOf(const S& s) const { return number(const_cast<S&>(s)); }
  bool& flagOf(const S& s) const { return flag(const_cast<S&>(s)); }
  Vec2& vec2Of(const S& s) const { return vec2(const_cast<S&>(s)); }
  std::vector<double> vectorOf(const S& s) const { return get_vector(s); }
  Vec2List& vec2ListOf(const S& s) const { return vec2_list(const_cast<S&>(s)); }
  std::uint64_t& unsignedOf(const S& s) const { return unsigned_int(const_cast<S&>(s)); }

  /// The last part of the dotted name ("rate" of "camera.rate").
  std::string leaf() const { return name.substr(name.rfind('.') + 1); }
  /// The group it belongs to ("camera" of "camera.rate", "" at the top).
  std::string group() const {
    const auto dot = name.rfind('.');
    return dot == std::string::npos ? "" : name.substr(0, dot);
  }
  /// What a value must be, for messages and docs: "> 0 bar", "in [0, 0.1] s", "an integer in [1, 4]".
  std::string requirement() const;
  /// Why v is refused ("0.2 s exceeds its bound: must be in [0, 0.1] s"), or nothing.
  std::optional<std::string> violation(double v) const;
};

/// A nested table: its name, one line of doc, whether giving it (a dict or a TOML table)
/// turns it on ("enabled" = true unless it says otherwise).
struct Group {
  std::string name, doc;
  bool enabled_when_given = false;
  /// Its keys are another table's, documented there: docs list the group only.
  bool documented_elsewhere = false;
};

template <class S>
struct Table;

/// An entry of a table declaration: one field, or a whole nested table.
template <class S>
struct Entry {
  std::vector<Field<S>> fields;
  std::vector<Group> groups;
  Entry(Field<S> f) : fields{std::move(f)} {}  // NOLINT: a field is an entry
  Entry(std::vector<Field<S>> f, std::vector<Group> g) : fields(std::move(f)), groups(std::move(g)) {}
};

template <class S>
struct Table {
  std::vector<Field<S>> fields;  ///< in declaration order (the docs' order)
  std::vector<Group> groups;

  Table(std::initializer_list<Entry<S>> entries) {
    for (const Entry<S>& e : entries) {
      fields.insert(fields.end(), e.fields.begin(), e.fields.end());
      groups.insert(groups.end(), e.groups.begin(), e.groups.end());
    }
  }
  const Field<S>* find(const std::string& name) const {
    for (const Field<S>& f : fields)
      if (f.name == name) return &f;
    return nullptr;
  }
  const Group* findGroup(const std::string& name) const {
    for (const Group& g : groups)
      if (g.name == name) return &g;
    return nullptr;
  }
  /// The keys a table at `prefix` ("" or a group's name) accepts, in declaration order:
  /// its fields' leaves and its sub-groups' last names.
  std::vector<std::string> keysAt(const std::string& prefix) const {
    std::vector<std::string> out;
    auto add = [&](const std::string& k) {
      for (const auto& o : out)
        if (o == k) return;
      out.push_back(k);
    };
    for (const Field<S>& f : fields) {
      if (f.group() == prefix) add(f.leaf());
      else if (isSubGroup(f.group(), prefix)) add(childOf(f.group(), prefix));
    }
    return out;
  }

 private:
  static bool isSubGroup(const std::string& g, const std::string& prefix) {
    return prefix.empty() ? !g.empty() : g.rfind(prefix + ".", 0) == 0;
  }
  static std::string childOf(const std::string& g, const std::string& prefix) {
    const std::string rest = prefix.empty() ? g : g.substr(prefix.size() + 1);
    return rest.substr(0, rest.find('.'));
  }
};

// ---- declaring fields ----------------------------------------------------------------------

namespace detail {
template <class S>
Field<S> make(std::string name, Kind kind, std::string unit, Bounds b, std::string doc) {
  Field<S> f;
  f.name = std::move(name), f.kind = kind, f.unit = std::move(unit), f.bounds = b, f.doc = std::move(doc);
  return f;
}
}  // namespace detail

template <class S>
Field<S> number(std::string name, double S::*m, std::string unit, Bounds b, std::string doc) {
  Field<S> f = detail::make<S>(std::move(name), Kind::Number, std::move(unit), b, std::move(doc));
  f.number = [m](S& s) -> double& { return s.*m; };
  return f;
}

template <class S>
Field<S> integer(std::string name, int S::*m, Bounds b, std::string doc) {
  Field<S> f = detail::make<S>(std::move(name), Kind::Integer, "", b, std::move(doc));
  f.get_int = [m](const S& s) { return static_cast<std::int64_t>(s.*m); };
  f.set_int = [m](S& s, std::int64_t v) { s.*m = static_cast<int>(v); };
  return f;
}

/// A 64-bit seed: any integer >= 0.
template <class S>
Field<S> seed(std::string name, std::uint64_t S::*m, std::string doc) {
  Field<S> f = detail::make<S>(std::move(name), Kind::Unsigned, "", nonNegative(), std::move(doc));
  f.unsigned_int = [m](S& s) -> std::uint64_t& { return s.*m; };
  return f;
}

template <class S>
Field<S> flag(std::string name, bool S::*m, std::string doc) {
  Field<S> f = detail::make<S>(std::move(name), Kind::Bool, "", Bounds{}, std::move(doc));
  f.flag = [m](S& s) -> bool& { return s.*m; };
  return f;
}

/// One of named values of an enum E: the value of choices[i].first is choices[i].second.
template <class S, class E>
Field<S> choice(std::string name, E S::*m, std::vector<std::pair<std::string, E>> choices, std::string doc) {
  Field<S> f = detail::make<S>(std::move(name), Kind::Choice, "", Bounds{}, std::move(doc));
  std::vector<E> values;
  for (auto& [k, v] : choices) f.choices.push_back(k), values.push_back(v);
  f.get_choice = [m, values](const S& s) {
    for (std::size_t i = 0; i < values.size(); ++i)
      if (values[i] == s.*m) return static_cast<int>(i);
    return -1;
  };
  f.set_choice = [m, values](S& s, int i) { s.*m = values.at(static_cast<std::size_t>(i)); };
  return f;
}

template <class S>
Field<S> vec2(std::string name, Vec2 S::*m, std::string unit, Bounds b, std::string doc) {
  Field<S> f = detail::make<S>(std::move(name), Kind::Vec2, std::move(unit), b, std::move(doc));
  f.vec2 = [m](S& s) -> Vec2& { return s.*m; };
  return f;
}

template <class S>
Field<S> vector(std::string name, std::vector<double> S::*m, std::string unit, Bounds b, std::string doc) {
  Field<S> f = detail::make<S>(std::move(name), Kind::Vector, std::move(unit), b, std::move(doc));
  f.get_vector = [m](const S& s) { return s.*m; };
  f.set_vector = [m](S& s, const std::vector<double>& v) { s.*m = v; };
  return f;
}

/// A gain vector (Eigen): one entry applies to every segment, or one per segment.
template <class S>
Field<S> vector(std::string name, Eigen::VectorXd S::*m, std::string unit, Bounds b, std::string doc) {
  Field<S> f = detail::make<S>(std::move(name), Kind::Vector, std::move(unit), b, std::move(doc));
  f.get_vector = [m](const S& s) { return std::vector<double>((s.*m).data(), (s.*m).data() + (s.*m).size()); };
  f.set_vector = [m](S& s, const std::vector<double>& v) {
    s.*m = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  };
  return f;
}

template <class S>
Field<S> vec2List(std::string name, Vec2List S::*m, std::string unit, Bounds b, std::string doc) {
  Field<S> f = detail::make<S>(std::move(name), Kind::Vec2List, std::move(unit), b, std::move(doc));
  f.vec2_list = [m](S& s) -> Vec2List& { return s.*m; };
  return f;
}

/// How a nested table behaves: giving it turns it on; its bounds hold only while its
/// "enabled" field is true (a switched-off obstacle may keep any numbers).
struct NestedOptions {
  bool enabled_when_given = false;
  bool checked_only_when_enabled = false;
  bool documented_elsewhere = false;
};

namespace detail {
// The sub-table's field f, reached through `get` from the outer struct.
template <class S, class Sub, class Get>
Field<S> lift(const Field<Sub>& f, Get get, const std::string& prefix,
              const std::function<bool(const S&)>& guard) {
  Field<S> o;
  o.name = prefix.empty() ? f.name : prefix + "." + f.name;
  o.kind = f.kind, o.unit = f.unit, o.bounds = f.bounds, o.doc = f.doc;
  o.choices = f.choices, o.none_at = f.none_at, o.none_reads_as = f.none_reads_as, o.per_segment = f.per_segment;
  o.infinity_ok = f.infinity_ok, o.file_key = f.file_key, o.file_unit = f.file_unit, o.file_scale = f.file_scale;
  o.host_sets = f.host_sets, o.as_written = f.as_written, o.max_entries = f.max_entries;
  auto sub = [get](const S& s) -> Sub& { return get(const_cast<S&>(s)); };
  if (f.number) o.number = [sub, g = f.number](S& s) -> double& { return g(sub(s)); };
  if (f.written) o.written = [sub, g = f.written](const S& s) { return g(sub(s)); };
  if (f.get_int) o.get_int = [sub, g = f.get_int](const S& s) { return g(sub(s)); };
  if (f.set_int) o.set_int = [sub, g = f.set_int](S& s, std::int64_t v) { g(sub(s), v); };
  if (f.unsigned_int) o.unsigned_int = [sub, g = f.unsigned_int](S& s) -> std::uint64_t& { return g(sub(s)); };
  if (f.flag) o.flag = [sub, g = f.flag](S& s) -> bool& { return g(sub(s)); };
  if (f.get_choice) o.get_choice = [sub, g = f.get_choice](const S& s) { return g(sub(s)); };
  if (f.set_choice) o.set_choice = [sub, g = f.set_choice](S& s, int v) { g(sub(s), v); };
  if (f.vec2) o.vec2 = [sub, g = f.vec2](S& s) -> Vec2& { return g(sub(s)); };
  if (f.get_vector) o.get_vector = [sub, g = f.get_vector](const S& s) { return g(sub(s)); };
  if (f.set_vector) o.set_vector = [sub, g = f.set_vector](S& s, const std::vector<double>& v) { g(sub(s), v); };
  if (f.vec2_list) o.vec2_list = [sub, g = f.vec2_list](S& s) -> Vec2List& { return g(sub(s)); };
  o.active = [sub, inner = f.active, guard](const S& s) { return (!guard || guard(s)) && (!inner || inner(sub(s))); };
  return o;
}

template <class S, class Sub, class Get>
Entry<S> nestedVia(const std::string& name, Get get, const Table<Sub>& sub, std::string doc, NestedOptions opts) {
  std::function<bool(const S&)> guard;
  if (opts.checked_only_when_enabled) {
    const Field<Sub>* en = sub.find("enabled");
    if (en == nullptr || en->kind != Kind::Bool) throw std::logic_error(name + ": no 'enabled' flag to check by");
    guard = [get, flag = en->flag](const S& s) { return flag(get(const_cast<S&>(s))); };
  }
  std::vector<Field<S>> fields;
  for (const Field<Sub>& f : sub.fields) fields.push_back(lift<S, Sub>(f, get, name, guard));
  std::vector<Group> groups;
  if (!name.empty()) groups.push_back(Group{name, std::move(doc), opts.enabled_when_given, opts.documented_elsewhere});
  for (const Group& g : sub.groups)
    groups.push_back(Group{name.empty() ? g.name : name + "." + g.name, g.doc, g.enabled_when_given,
                           g.documented_elsewhere || opts.documented_elsewhere});
  return Entry<S>(std::move(fields), std::move(groups));
}
}  // namespace detail

/// The table `sub` of the member m, as "name.field" entries of the outer table.
template <class S, class Sub>
Entry<S> nested(const std::string& name, Sub S::*m, const Table<Sub>& sub, std::string doc,
                NestedOptions opts = {}) {
  return detail::nestedVia<S, Sub>(name, [m](S& s) -> Sub& { return s.*m; }, sub, std::move(doc), opts);
}

/// The same for an element of an array member (a gripper's finger[i]).
template <class S, class Sub, std::size_t N>
Entry<S> nested(const std::string& name, std::array<Sub, N> S::*m, std::size_t i, const Table<Sub>& sub,
                std::string doc, NestedOptions opts = {}) {
  return detail::nestedVia<S, Sub>(name, [m, i](S& s) -> Sub& { return (s.*m)[i]; }, sub, std::move(doc), opts);
}

/// The fields of the member m's table as the outer table's own (no group): a sub-struct the
/// user does not see as a table (the gripper's frame).
template <class S, class Sub>
Entry<S> inlined(Sub S::*m, const Table<Sub>& sub) {
  return detail::nestedVia<S, Sub>("", [m](S& s) -> Sub& { return s.*m; }, sub, "", {});
}

// ---- bounds --------------------------------------------------------------------------------

template <class S>
std::string Field<S>::requirement() const {
  const Bounds& b = bounds;
  const bool integral = kind == Kind::Integer || kind == Kind::Unsigned;
  const std::string lo = formatNumber(b.lo), hi = formatNumber(b.hi);
  std::string text;
  if (std::isfinite(b.lo) && std::isfinite(b.hi))
    text = "in " + std::string(b.lo_open ? "(" : "[") + lo + ", " + hi + (b.hi_open ? ")" : "]");
  else if (std::isfinite(b.lo))
    text = std::string(b.lo_open ? "> " : ">= ") + lo;
  else if (std::isfinite(b.hi))
    text = std::string(b.hi_open ? "< " : "<= ") + hi;
  if (integral) return text.empty() ? "an integer" : "an integer " + text;
  if (text.empty()) return "finite";
  return withUnit(text, unit);
}

template <class S>
std::optional<std::string> Field<S>::violation(double v) const {
  const bool integral = kind == Kind::Integer || kind == Kind::Unsigned;
  if (none_at && v >= *none_at) return std::nullopt;  // "never" (None)
  if (infinity_ok && v == kInf) return std::nullopt;  // "none"
  if (integral ? (bounds.contains(v) && v == std::floor(v)) : bounds.contains(v)) return std::nullopt;
  const std::string value = withUnit(formatNumber(v), integral ? "" : unit);
  if (!std::isfinite(v)) return value + " must be finite";
  if (!integral && bounds.aboveHigh(v)) return value + " exceeds its bound: must be " + requirement();
  return value + " must be " + requirement();
}

/// The first value of s outside its bounds, as (key, why): key "time_constant[1]" for an
/// entry of a list. Fields that are not active (a disabled group) are skipped.
template <class S>
std::optional<std::pair<std::string, std::string>> firstViolation(const Table<S>& table, const S& s) {
  auto check = [](const Field<S>& f, const std::string& key, double v)
      -> std::optional<std::pair<std::string, std::string>> {
    if (auto why = f.violation(v)) return std::make_pair(key, *why);
    return std::nullopt;
  };
  for (const Field<S>& f : table.fields) {
    if (f.active && !f.active(s)) continue;
    std::optional<std::pair<std::string, std::string>> bad;
    switch (f.kind) {
      case Kind::Number: bad = check(f, f.name, f.numberOf(s)); break;
      case Kind::Integer: bad = check(f, f.name, static_cast<double>(f.get_int(s))); break;
      case Kind::Vec2:
        for (int i = 0; i < 2 && !bad; ++i)
          bad = check(f, f.name + "[" + std::to_string(i) + "]", f.vec2Of(s)[i]);
        break;
      case Kind::Vector: {
        const std::vector<double> v = f.vectorOf(s);
        for (std::size_t i = 0; i < v.size() && !bad; ++i)
          bad = check(f, f.name + "[" + std::to_string(i) + "]", v[i]);
        break;
      }
      case Kind::Vec2List: {
        const auto& v = f.vec2ListOf(s);
        for (std::size_t i = 0; i < v.size() && !bad; ++i)
          for (int j = 0; j < 2 && !bad; ++j)
            bad = check(f, f.name + "[" + std::to_string(i) + "][" + std::to_string(j) + "]", v[i][j]);
        break;
      }
      case Kind::Choice:
        if (f.get_choice(s) < 0) bad = std::make_pair(f.name, std::string("is not one of its choices"));
        break;
      case Kind::Unsigned:
      case Kind::Bool: break;
    }
    if (bad) return bad;
  }
  return std::nullopt;
}

/// The table as a config file spells it: each field under its file key, unit and bounds (in
/// the file's unit), file_scale left on it for the reader to store written * file_scale.
template <class S>
Table<S> asWritten(const Table<S>& t) {
  Table<S> out = t;
  for (Field<S>& f : out.fields) {
    if (f.file_key.empty()) continue;
    const std::string g = f.group();
    f.name = g.empty() ? f.file_key : g + "." + f.file_key;
    f.unit = f.file_unit;
    f.bounds.lo /= f.file_scale, f.bounds.hi /= f.file_scale;
    f.as_written = true;
  }
  return out;
}

/// "'a', 'b' or 'c'" for messages.
template <class S>
std::string choiceList(const Field<S>& f) {
  std::string out;
  for (std::size_t i = 0; i < f.choices.size(); ++i)
    out += (i == 0 ? "" : i + 1 == f.choices.size() ? " or " : ", ") + ("'" + f.choices[i] + "'");
  return out;
}

inline std::string joinKeys(const std::vector<std::string>& keys) {
  std::string out;
  for (const auto& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

}  // namespace softgrip::settings
