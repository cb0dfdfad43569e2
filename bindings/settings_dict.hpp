// A settings table (core/settings.hpp) <-> a Python dict: the one dict reader and writer of
// every declared settings struct, and the table itself for Python (softgrip.sweep, docs).
// Unknown keys raise KeyError, values of the wrong kind or out of bounds ValueError, both
// naming the dotted key.
#pragma once

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "convert.hpp"
#include "softgrip/core/settings.hpp"

namespace softgrip::py_bind {

namespace py = pybind11;

namespace settings_dict {

using settings::Field;
using settings::Kind;
using settings::Table;

inline std::string typeName(py::handle v) { return py::str(py::type::of(v).attr("__name__")); }

inline bool isBool(py::handle v) {
  return py::isinstance<py::bool_>(v) || typeName(v) == "bool_";  // numpy's too
}

inline std::string qualified(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

// The reader of one table: `where` heads every message ("VirtualRig config").
template <class S>
class Reader {
 public:
  Reader(const Table<S>& table, std::string where) : t_(table), where_(std::move(where)) {}

  void read(const py::dict& d, const std::string& prefix, S& s) const {
    const auto known = t_.keysAt(prefix);
    for (auto item : d) {
      const std::string k = py::str(item.first);
      if (std::find(known.begin(), known.end(), k) == known.end())
        throw py::key_error(where_ + (prefix.empty() ? "" : " '" + prefix + "'") + ": unknown key '" + k +
                            "'; expected one of: " + settings::joinKeys(known));
    }
    for (auto item : d) {
      const std::string key = qualified(prefix, py::str(item.first));
      if (const settings::Group* g = t_.findGroup(key)) group(*g, item.second, s);
      else field(*t_.find(key), item.second, s);
    }
  }

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw py::value_error(where_ + ": " + key + ": " + why);
  }
  void checked(const Field<S>& f, const std::string& key, double v) const {
    if (auto why = f.violation(v)) throw py::value_error(where_ + ": " + key + " = " + *why);
  }

  void group(const settings::Group& g, py::handle v, S& s) const {
    if (v.is_none()) return;  // the defaults
    if (!py::isinstance<py::dict>(v)) fail(g.name, "expected a dict, got " + typeName(v));
    if (g.enabled_when_given)
      if (const Field<S>* en = t_.find(g.name + ".enabled")) en->flag(s) = true;
    read(v.cast<py::dict>(), g.name, s);
  }

  double number(py::handle v, const std::string& key) const {
    if (isBool(v)) fail(key, "expected a number, got " + typeName(v));
    try {
      return v.cast<double>();
    } catch (const py::cast_error&) {
      fail(key, "expected a number, got " + typeName(v));
    }
  }

  void field(const Field<S>& f, py::handle v, S& s) const {
    const std::string& key = f.name;
    switch (f.kind) {
      case Kind::Number: {
        const double x = v.is_none() && f.none_reads_as ? *f.none_reads_as : number(v, key);
        checked(f, key, x);
        f.number(s) = x;
        break;
      }
      case Kind::Integer: {
        const double x = number(v, key);
        if (x != std::floor(x)) fail(key, "expected an integer, got " + std::string(py::str(v)));
        checked(f, key, x);
        f.set_int(s, static_cast<std::int64_t>(x));
        break;
      }
      case Kind::Unsigned:
        try {
          if (isBool(v) || !py::isinstance<py::int_>(v)) throw py::cast_error();
          f.unsigned_int(s) = v.cast<std::uint64_t>();
        } catch (const py::cast_error&) {
          fail(key, "expected an integer >= 0, got " + std::string(py::str(v)));
        }
        break;
      case Kind::Bool:
        if (!isBool(v)) fail(key, "expected True or False, got " + typeName(v));
        f.flag(s) = v.cast<bool>();
        break;
      case Kind::Choice: {
        const std::string c = py::isinstance<py::str>(v) ? std::string(py::str(v)) : "";
        for (std::size_t i = 0; i < f.choices.size(); ++i)
          if (f.choices[i] == c) return f.set_choice(s, static_cast<int>(i));
        fail(key, "expected " + settings::choiceList(f) + ", got '" + std::string(py::str(v)) + "'");
      }
      case Kind::Vec2: {
        const Eigen::VectorXd x = vectorArg(v, 2, key.c_str());
        for (int i = 0; i < 2; ++i) checked(f, key + "[" + std::to_string(i) + "]", x[i]);
        f.vec2(s) = x;
        break;
      }
      case Kind::Vector: {
        std::vector<double> x;
        if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) {
          x = {number(v, key)};  // one number: a list of one
        } else {
          const Array a = asArray(v, key.c_str());
          if (a.ndim() > 1) fail(key, "expected a number or shape (k,), got " + shapeOf(a));
          x.assign(a.data(), a.data() + (a.ndim() == 0 ? 1 : a.shape(0)));  // a numpy scalar: one
        }
        if (f.max_entries != 0 && x.size() > f.max_entries)
          fail(key, "expected a number or at most " + std::to_string(f.max_entries) + " entries, got " +
                        std::to_string(x.size()));
        for (std::size_t i = 0; i < x.size(); ++i) checked(f, key + "[" + std::to_string(i) + "]", x[i]);
        f.set_vector(s, x);
        break;
      }
      case Kind::Vec2List: {
        settings::Vec2List x;
        if (py::len(v) > 0) {
          const Eigen::MatrixXd m = matrixArg(v, -1, 2, key.c_str());
          for (Eigen::Index i = 0; i < m.rows(); ++i) {
            for (int j = 0; j < 2; ++j)
              checked(f, key + "[" + std::to_string(i) + "][" + std::to_string(j) + "]", m(i, j));
            x.emplace_back(m(i, 0), m(i, 1));
          }
        }
        f.vec2_list(s) = x;
        break;
      }
    }
  }

  const Table<S>& t_;
  std::string where_;
};

// The value of one field as Python sees it.
template <class S>
py::object value(const Field<S>& f, const S& s) {
  switch (f.kind) {
    case Kind::Number: {
      const double v = f.written ? f.written(s) : f.numberOf(s);
      if (f.none_at && v >= *f.none_at) return py::none();
      return py::float_(v);
    }
    case Kind::Integer: return py::int_(f.get_int(s));
    case Kind::Unsigned: return py::int_(f.unsignedOf(s));
    case Kind::Bool: return py::bool_(f.flagOf(s));
    case Kind::Choice: {
      const int i = f.get_choice(s);
      return i < 0 ? py::object(py::none()) : py::object(py::str(f.choices[static_cast<std::size_t>(i)]));
    }
    case Kind::Vec2: return py::cast(std::vector<double>{f.vec2Of(s).x(), f.vec2Of(s).y()});
    case Kind::Vector: return py::cast(f.vectorOf(s));
    case Kind::Vec2List: {
      py::list out;
      for (const auto& v : f.vec2ListOf(s)) out.append(py::cast(std::vector<double>{v.x(), v.y()}));
      return out;
    }
  }
  return py::none();
}

// A default in the file's unit: numbers and lists of numbers times k.
inline py::object scaled(py::handle v, double k) {
  if (py::isinstance<py::float_>(v)) return py::float_(v.cast<double>() * k);
  if (py::isinstance<py::list>(v)) {
    py::list out;
    for (auto x : v) out.append(scaled(x, k));
    return out;
  }
  return py::reinterpret_borrow<py::object>(v);
}

}  // namespace settings_dict

/// The dict (nested groups as sub-dicts) -> s, over s's current values. `where` heads the
/// messages ("VirtualRig config").
template <class S>
void readSettings(py::handle d, const settings::Table<S>& table, S& s, const std::string& where) {
  if (!py::isinstance<py::dict>(d)) throw py::type_error(where + ": expected a dict or None");
  settings_dict::Reader<S>(table, where).read(d.cast<py::dict>(), "", s);
}

/// s as the dict readSettings reads, every key present (None: "never" numbers).
template <class S>
py::dict settingsDict(const S& s, const settings::Table<S>& table) {
  py::dict out;
  for (const auto& f : table.fields) {
    py::dict at = out;  // a handle: the sub-dicts are filled in place
    const std::string g = f.group();
    for (std::size_t start = 0; !g.empty();) {
      const auto dot = g.find('.', start);
      const py::str part(g.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
      if (!at.contains(part)) at[part] = py::dict();
      at = at[part].cast<py::dict>();
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    at[py::str(f.leaf())] = settings_dict::value(f, s);
  }
  return out;
}

/// The table for Python: one dict per field (name, kind, unit, default, lo, hi, lo_open,
/// hi_open, doc, choices, per_segment, none_means_never) and one per group (name, doc,
/// enabled_when_given), defaults from S{}.
template <class S>
py::dict settingsTable(const settings::Table<S>& table) {
  const S defaults{};
  py::list fields, groups;
  for (const auto& f : table.fields) {
    py::dict r;
    r["name"] = f.name;
    r["kind"] = settings::kindName(f.kind);
    r["unit"] = f.unit;
    r["default"] = settings_dict::value(f, defaults);
    if (f.as_written && f.file_scale != 1.0) r["default"] = settings_dict::scaled(r["default"], 1.0 / f.file_scale);
    const bool bounded = f.kind == settings::Kind::Number || f.kind == settings::Kind::Integer ||
                         f.kind == settings::Kind::Unsigned || f.kind == settings::Kind::Vec2 ||
                         f.kind == settings::Kind::Vector || f.kind == settings::Kind::Vec2List;
    r["lo"] = bounded ? f.bounds.lo : -settings::kInf;
    r["hi"] = bounded ? f.bounds.hi : settings::kInf;
    r["lo_open"] = f.bounds.lo_open;
    r["hi_open"] = f.bounds.hi_open;
    r["requirement"] = bounded ? f.requirement() : std::string();
    r["doc"] = f.doc;
    r["choices"] = f.choices;
    r["per_segment"] = f.per_segment;
    r["none_means_never"] = f.none_at.has_value();
    r["infinity_ok"] = f.infinity_ok;
    r["file_key"] = f.file_key;
    r["file_unit"] = f.file_unit;
    r["file_scale"] = f.file_scale;
    r["host_sets"] = f.host_sets;
    fields.append(r);
  }
  for (const auto& g : table.groups) {
    py::dict r;
    r["name"] = g.name;
    r["doc"] = g.doc;
    r["enabled_when_given"] = g.enabled_when_given;
    r["documented_elsewhere"] = g.documented_elsewhere;
    groups.append(r);
  }
  py::dict out;
  out["fields"] = fields;
  out["groups"] = groups;
  return out;
}

}  // namespace softgrip::py_bind
