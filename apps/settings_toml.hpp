// A settings table (core/settings.hpp) read from a TOML table: the apps' one reader of every
// declared settings struct. Strict like the rest of the rig config: a wrong type, a value out
// of its bounds or an unknown key is refused as "file:line:col: key: what is wrong", the
// unknown key with the list of the keys that table accepts.
#pragma once

#include <toml++/toml.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "config_error.hpp"
#include "softgrip/core/settings.hpp"

namespace softgrip::apps {

/// "a string", "an integer", ... for error messages about a TOML value.
inline const char* tomlTypeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date/time";
  }
}

template <class S>
class TomlSettingsReader {
 public:
  /// `path`: the dotted name of the TOML table read ("virtual_rig"), for messages.
  /// The keys are the table's as a file spells them (settings::asWritten: "valve_lag_ms"); a
  /// field the host sets (setByHost) is refused with its reason.
  TomlSettingsReader(const settings::Table<S>& table, std::string file, std::string path)
      : t_(settings::asWritten(table)), file_(std::move(file)), path_(std::move(path)) {
    for (const settings::Field<S>& f : t_.fields)
      if (!f.host_sets.empty()) refused_[f.name] = f.host_sets;
  }

  /// Top-level keys the caller reads itself: neither read nor refused here.
  TomlSettingsReader& alsoKnown(std::vector<std::string> keys) {
    also_ = std::move(keys);
    return *this;
  }
  /// A key of the table the file may not set, with the reason ("set by loop.rate_hz").
  TomlSettingsReader& refuse(const std::string& key, std::string why) {
    refused_[key] = std::move(why);
    return *this;
  }
  /// An old key: refused with the new key's name and the value converted (value * scale).
  TomlSettingsReader& renamed(const std::string& old_key, std::string new_key, double scale) {
    renamed_[old_key] = {std::move(new_key), scale};
    return *this;
  }

  /// A per-segment list must have 1 entry (every segment) or this many (0: any).
  TomlSettingsReader& segments(std::size_t n) {
    segments_ = n;
    return *this;
  }

  /// Reads the given keys into s (the others keep their values).
  void read(const toml::table& t, S& s) const { readTable(t, "", s); }

  [[noreturn]] void fail(const std::string& key, const std::string& why, const toml::node& n) const {
    std::ostringstream os;
    os << file_ << ":" << n.source().begin.line << ":" << n.source().begin.column << ": "
       << qualified(key) << ": " << why;
    throw ConfigError(os.str());
  }

 private:
  struct Rename {
    std::string to;
    double scale;
  };

  std::string qualified(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  static std::string join(const std::string& prefix, const std::string& k) {
    return prefix.empty() ? k : prefix + "." + k;
  }

  void readTable(const toml::table& t, const std::string& prefix, S& s) const {
    for (auto&& [k, node] : t) {
      const std::string key = join(prefix, std::string(k.str()));
      if (prefix.empty() && std::find(also_.begin(), also_.end(), key) != also_.end()) continue;
      if (auto r = refused_.find(key); r != refused_.end()) fail(key, r->second, node);
      if (auto r = renamed_.find(key); r != renamed_.end()) refuseRenamed(key, r->second, node);
      if (const settings::Group* g = t_.findGroup(key)) {
        const toml::table* sub = node.as_table();
        if (sub == nullptr) fail(key, std::string("expected a table, got ") + typeName(node), node);
        if (g->enabled_when_given)
          if (const settings::Field<S>* en = t_.find(key + ".enabled")) en->flag(s) = true;
        readTable(*sub, key, s);
      } else if (const settings::Field<S>* f = t_.find(key)) {
        readField(*f, node, s);
      } else {
        std::vector<std::string> known = t_.keysAt(prefix);
        if (prefix.empty()) known.insert(known.end(), also_.begin(), also_.end());
        fail(key, "unknown key; expected one of: " + settings::joinKeys(known), node);
      }
    }
  }

  [[noreturn]] void refuseRenamed(const std::string& key, const Rename& r, const toml::node& n) const {
    std::string hint = r.to;
    if (const auto v = n.value<double>()) hint += " = " + settings::formatNumber(*v * r.scale);
    if (const settings::Field<S>* f = t_.find(r.to); f != nullptr && !f->unit.empty()) hint += " (" + f->unit + ")";
    fail(key, "renamed: write " + qualified(hint), n);
  }

  static const char* typeName(const toml::node& n) { return tomlTypeName(n); }

  double number(const settings::Field<S>& f, const std::string& key, const toml::node& n) const {
    double v = 0.0;
    if (n.is_floating_point()) v = **n.as_floating_point();
    else if (n.is_integer()) v = static_cast<double>(**n.as_integer());
    else fail(key, std::string("expected a number, got ") + typeName(n), n);
    if (auto why = f.violation(v)) fail(key, *why, n);
    return v;
  }

  std::vector<double> numbers(const settings::Field<S>& f, const std::string& key, const toml::node& n,
                              std::size_t size = 0) const {
    const toml::array* a = n.as_array();
    if (a == nullptr) fail(key, std::string("expected an array of numbers, got ") + typeName(n), n);
    if (size != 0 && a->size() != size)
      fail(key, "expected an array of " + std::to_string(size) + " numbers, got " + std::to_string(a->size()), n);
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) out.push_back(number(f, key + "[" + std::to_string(i) + "]", *a->get(i)));
    return out;
  }

  void readField(const settings::Field<S>& f, const toml::node& n, S& s) const {
    const std::string& key = f.name;
    switch (f.kind) {
      case settings::Kind::Number: f.number(s) = number(f, key, n) * f.file_scale; break;
      case settings::Kind::Integer:
      case settings::Kind::Unsigned: {
        if (!n.is_integer()) fail(key, std::string("expected an integer, got ") + typeName(n), n);
        const std::int64_t v = **n.as_integer();
        if (auto why = f.violation(static_cast<double>(v))) fail(key, *why, n);
        if (f.kind == settings::Kind::Integer) f.set_int(s, v);
        else f.unsigned_int(s) = static_cast<std::uint64_t>(v);
        break;
      }
      case settings::Kind::Bool:
        if (!n.is_boolean()) fail(key, std::string("expected true or false, got ") + typeName(n), n);
        f.flag(s) = **n.as_boolean();
        break;
      case settings::Kind::Choice: {
        if (!n.is_string()) fail(key, std::string("expected a string, got ") + typeName(n), n);
        const std::string v = **n.as_string();
        for (std::size_t i = 0; i < f.choices.size(); ++i)
          if (f.choices[i] == v) return f.set_choice(s, static_cast<int>(i));
        fail(key, "must be one of " + settings::choiceList(f) + ", not '" + v + "'", n);
      }
      case settings::Kind::Vec2: {
        const std::vector<double> v = numbers(f, key, n, 2);
        f.vec2(s) = settings::Vec2(v[0], v[1]) * f.file_scale;
        break;
      }
      case settings::Kind::Vector: {
        std::vector<double> v = n.is_array() ? numbers(f, key, n) : std::vector<double>{number(f, key, n)};
        const std::size_t most = f.per_segment && segments_ != 0 ? segments_ : f.max_entries;
        if (most != 0 && v.size() > most)
          fail(key, "expected a number or an array of " + std::to_string(most) + (f.per_segment ? " (one per segment)" : "") +
                        ", got " + std::to_string(v.size()) + " entries", n);
        for (double& x : v) x *= f.file_scale;
        f.set_vector(s, v);
        break;
      }
      case settings::Kind::Vec2List: {
        const toml::array* a = n.as_array();
        if (a == nullptr) fail(key, std::string("expected an array of [x, y] pairs, got ") + typeName(n), n);
        settings::Vec2List out;
        for (std::size_t i = 0; i < a->size(); ++i) {
          const std::vector<double> v = numbers(f, key + "[" + std::to_string(i) + "]", *a->get(i), 2);
          out.emplace_back(v[0], v[1]);
        }
        f.vec2_list(s) = out;
        break;
      }
    }
  }

  const settings::Table<S> t_;
  std::string file_, path_;
  std::vector<std::string> also_;
  std::map<std::string, std::string> refused_;
  std::map<std::string, Rename> renamed_;
  std::size_t segments_ = 0;
};

/// Where in the file the dotted `key` ("camera.rate", "force.times[2]", "a/b": a) under the
/// table `t` was written, or t itself when the key was not written (a default).
inline const toml::node& locate(const toml::table& t, std::string key) {
  key = key.substr(0, key.find('/'));
  if (const toml::node* n = t.at_path(key).node()) return *n;
  const auto dot = key.rfind('.');
  if (dot != std::string::npos) return locate(t, key.substr(0, dot));
  return t;
}

}  // namespace softgrip::apps
