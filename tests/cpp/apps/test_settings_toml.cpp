// The settings table's TOML reader (apps/settings_toml.hpp) on every field of the virtual
// rig's real table and on a table that gains a field: a new declaration line is all a new
// setting needs for the reader to accept it, check its bounds and list it among the known keys.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "settings_toml.hpp"
#include "softgrip/control/controller_settings.hpp"
#include "softgrip/plant/virtual_rig_config.hpp"

using namespace softgrip;
using namespace softgrip::apps;

namespace {

// The value of f in s as TOML text, written independently of the reader (std::ostream).
template <class S>
std::string tomlText(const settings::Field<S>& f, const S& s) {
  std::ostringstream os;
  os.precision(17);
  auto num = [&](double v) { os << std::showpoint << v << std::noshowpoint; };
  switch (f.kind) {
    case settings::Kind::Number: num(f.numberOf(s)); break;
    case settings::Kind::Integer: os << f.get_int(s); break;
    case settings::Kind::Unsigned: os << f.unsignedOf(s); break;
    case settings::Kind::Bool: os << (f.flagOf(s) ? "true" : "false"); break;
    case settings::Kind::Choice: os << '"' << f.choices.at(static_cast<std::size_t>(f.get_choice(s))) << '"'; break;
    case settings::Kind::Vec2: os << "["; num(f.vec2Of(s)[0]); os << ", "; num(f.vec2Of(s)[1]); os << "]"; break;
    case settings::Kind::Vector:
      os << "[";
      for (std::size_t i = 0; i < f.vectorOf(s).size(); ++i) { if (i) os << ", "; num(f.vectorOf(s)[i]); }
      os << "]";
      break;
    case settings::Kind::Vec2List:
      os << "[";
      for (std::size_t i = 0; i < f.vec2ListOf(s).size(); ++i) {
        if (i) os << ", ";
        os << "["; num(f.vec2ListOf(s)[i][0]); os << ", "; num(f.vec2ListOf(s)[i][1]); os << "]";
      }
      os << "]";
      break;
  }
  return os.str();
}

// "key = value" under the table header of the key's group.
template <class S>
std::string tomlLine(const settings::Field<S>& f, const std::string& value) {
  const std::string g = f.group();
  return (g.empty() ? "" : "[" + g + "]\n") + f.leaf() + " = " + value + "\n";
}

template <class S>
S readToml(const settings::Table<S>& t, const std::string& text) {
  const toml::table tbl = toml::parse(std::string_view(text), std::string_view("test.toml"));
  S s{};
  TomlSettingsReader<S>(t, "test.toml", "").read(tbl, s);
  return s;
}

template <class S>
std::string errorOf(const settings::Table<S>& t, const std::string& text) {
  try {
    readToml(t, text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// A value beside the default (in bounds) to see that the reader really stores it.
double nudged(const settings::Bounds& b, double v) {
  for (double c : {v + 0.5, v * 0.5, v - 0.5, b.lo, b.hi})
    if (c != v && b.contains(c)) return c;
  return v;
}

}  // namespace

TEST(SettingsToml, EveryFieldOfTheVirtualRigTableIsReadAtAnotherValue) {
  const auto& t = virtualRigSettings();
  for (const auto& f : t.fields) {
    VirtualRigConfig want{};
    switch (f.kind) {
      case settings::Kind::Number: f.number(want) = nudged(f.bounds, f.numberOf(want)); break;
      case settings::Kind::Integer: f.set_int(want, f.get_int(want) + (f.bounds.contains(f.get_int(want) + 1.0) ? 1 : -1)); break;
      case settings::Kind::Unsigned: f.unsigned_int(want) += 7; break;
      case settings::Kind::Bool: f.flag(want) = !f.flagOf(want); break;
      case settings::Kind::Choice: f.set_choice(want, (f.get_choice(want) + 1) % static_cast<int>(f.choices.size())); break;
      case settings::Kind::Vec2: f.vec2(want) += settings::Vec2(0.25, -0.5); break;
      case settings::Kind::Vector: f.set_vector(want, {0.125, 0.25, 0.5}); break;
      case settings::Kind::Vec2List: f.vec2_list(want) = {settings::Vec2(1, 2), settings::Vec2(3, 4)}; break;
    }
    const std::string text = tomlLine(f, tomlText(f, want));
    const VirtualRigConfig got = readToml(t, text);
    EXPECT_EQ(tomlText(f, got), tomlText(f, want)) << f.name << " from\n" << text;
  }
}

TEST(SettingsToml, EveryBoundedFieldRefusesAValueJustOutsideNamingKeyAndBound) {
  const auto& t = virtualRigSettings();
  int checked = 0;
  for (const auto& f : t.fields) {
    if (f.kind != settings::Kind::Number && f.kind != settings::Kind::Integer) continue;
    for (double bad : {f.bounds.lo_open ? f.bounds.lo : f.bounds.lo - 1.0, f.bounds.hi_open ? f.bounds.hi : f.bounds.hi + 1.0}) {
      if (!std::isfinite(bad)) continue;
      std::ostringstream v;
      v.precision(17);
      if (f.kind == settings::Kind::Integer) v << static_cast<long long>(bad);
      else v << std::showpoint << bad;
      const std::string e = errorOf(t, tomlLine(f, v.str()));
      EXPECT_NE(e.find("test.toml:"), std::string::npos) << f.name << ": " << e;
      EXPECT_NE(e.find(f.name + ": "), std::string::npos) << f.name << ": " << e;
      EXPECT_NE(e.find("must be " + f.requirement()), std::string::npos) << f.name << ": " << e;
      ++checked;
    }
  }
  EXPECT_GE(checked, 15);  // the table's bounded numbers: at least one per positive/non-negative key
}

// ---- a table that gains a field: only its declaration changes -------------------------------

namespace {
struct Nozzle {
  bool enabled = false;
  double bore = 0.002;
};
struct Probe {
  double gain = 1.0;
  int order = 2;
  Nozzle nozzle;
  double added = 0.5;  // the new setting (in Probe's table below, not in the "before" one)
};

settings::Table<Nozzle> nozzleTable() {
  using namespace settings;
  return {flag("enabled", &Nozzle::enabled, "on"), number("bore", &Nozzle::bore, "m", positive(), "bore")};
}

// The declaration before and after the new line: everything else (the reader) is shared.
settings::Table<Probe> probeTable(bool with_added) {
  using namespace settings;
  if (!with_added)
    return {number("gain", &Probe::gain, "", nonNegative(), "a gain"),
            integer("order", &Probe::order, closed(1, 4), "an order"),
            nested("nozzle", &Probe::nozzle, nozzleTable(), "a nozzle", {true, true})};
  return {number("gain", &Probe::gain, "", nonNegative(), "a gain"),
          integer("order", &Probe::order, closed(1, 4), "an order"),
          nested("nozzle", &Probe::nozzle, nozzleTable(), "a nozzle", {true, true}),
          number("added", &Probe::added, "s", closed(0.0, 1.0), "the new setting")};  // the one new line
}
}  // namespace

TEST(SettingsToml, AFieldAddedToTheDeclarationIsReadCheckedAndListed) {
  const auto before = probeTable(false), after = probeTable(true);
  // before: an unknown key, and the message lists the keys there are
  const std::string unknown = errorOf(before, "added = 0.75\n");
  EXPECT_NE(unknown.find("added: unknown key; expected one of: gain, order, nozzle"), std::string::npos) << unknown;
  // after: read, bounds checked and named, listed among the known keys
  EXPECT_DOUBLE_EQ(readToml(after, "added = 0.75\n").added, 0.75);
  EXPECT_NE(errorOf(after, "added = 1.5\n").find("test.toml:1:9: added: 1.5 s exceeds its bound: must be in [0, 1] s"),
            std::string::npos)
      << errorOf(after, "added = 1.5\n");
  EXPECT_NE(errorOf(after, "typo = 1\n").find("expected one of: gain, order, nozzle, added"), std::string::npos);
  // ... and validate()-style checks see it through the same table
  Probe p;
  p.added = -1.0;
  const auto v = settings::firstViolation(after, p);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->first, "added");
  EXPECT_FALSE(settings::firstViolation(before, p).has_value());
  // nested tables: giving one enables it; its bounds hold only while enabled
  const Probe n = readToml(after, "[nozzle]\nbore = 0.003\n");
  EXPECT_TRUE(n.nozzle.enabled);
  EXPECT_DOUBLE_EQ(n.nozzle.bore, 0.003);
  Probe off;
  off.nozzle.bore = -1.0;
  EXPECT_FALSE(settings::firstViolation(after, off).has_value());
  off.nozzle.enabled = true;
  EXPECT_EQ(settings::firstViolation(after, off)->first, "nozzle.bore");
}

// ---- the controllers' gains tables (control/controller_settings.hpp) ------------------------
// Every field of every gains table is read from the rig's TOML spelling (valve_lag_ms for the
// struct's valve_lag in s) at a value beside its default, and a field the rig sets itself is
// refused with the reason; a field added to a declaration is covered with no edit here.

namespace {
// The field's value in the file's unit (stored / file_scale) as TOML text.
template <class S>
std::string writtenText(const settings::Field<S>& f, const S& s) {
  S scaled = s;
  const double k = 1.0 / f.file_scale;
  switch (f.kind) {
    case settings::Kind::Number: f.number(scaled) *= k; break;
    case settings::Kind::Vec2: f.vec2(scaled) *= k; break;
    case settings::Kind::Vector: {
      std::vector<double> v = f.vectorOf(s);
      for (double& x : v) x *= k;
      f.set_vector(scaled, v);
      break;
    }
    default: break;
  }
  return tomlText(f, scaled);
}

template <class S>
void nudge(const settings::Field<S>& f, S& s) {
  switch (f.kind) {
    case settings::Kind::Number: f.number(s) = nudged(f.bounds, f.numberOf(s)); break;
    case settings::Kind::Integer: f.set_int(s, f.get_int(s) + (f.bounds.contains(f.get_int(s) + 1.0) ? 1 : -1)); break;
    case settings::Kind::Unsigned: f.unsigned_int(s) += 7; break;
    case settings::Kind::Bool: f.flag(s) = !f.flagOf(s); break;
    case settings::Kind::Choice: f.set_choice(s, (f.get_choice(s) + 1) % static_cast<int>(f.choices.size())); break;
    case settings::Kind::Vec2: f.vec2(s) = settings::Vec2(nudged(f.bounds, f.vec2Of(s)[0]), nudged(f.bounds, f.vec2Of(s)[1])); break;
    case settings::Kind::Vector: f.set_vector(s, {nudged(f.bounds, 0.125), nudged(f.bounds, 0.25)}); break;
    case settings::Kind::Vec2List: f.vec2_list(s) = {settings::Vec2(1, 2)}; break;
  }
}

// Equal up to the rounding of the unit's factor (x / 1e-3 * 1e-3).
template <class S>
void expectSame(const settings::Field<S>& f, const S& got, const S& want, const std::string& text) {
  auto near = [&](double a, double b) { EXPECT_NEAR(a, b, 1e-12 * std::max(1.0, std::abs(b))) << f.name << " from\n" << text; };
  switch (f.kind) {
    case settings::Kind::Number: near(f.numberOf(got), f.numberOf(want)); break;
    case settings::Kind::Vec2: for (int i = 0; i < 2; ++i) near(f.vec2Of(got)[i], f.vec2Of(want)[i]); break;
    case settings::Kind::Vector: {
      const auto a = f.vectorOf(got), b = f.vectorOf(want);
      ASSERT_EQ(a.size(), b.size()) << f.name;
      for (std::size_t i = 0; i < a.size(); ++i) near(a[i], b[i]);
      break;
    }
    default: EXPECT_EQ(tomlText(f, got), tomlText(f, want)) << f.name << " from\n" << text;
  }
}

template <class S>
int everyGainIsReadInItsFileSpelling(const settings::Table<S>& table) {
  const settings::Table<S> written = settings::asWritten(table);
  int read = 0;
  for (std::size_t i = 0; i < table.fields.size(); ++i) {
    const auto& f = table.fields[i];
    const auto& w = written.fields[i];
    S want{};
    nudge(f, want);
    const std::string text = tomlLine(w, writtenText(f, want));
    if (!f.host_sets.empty()) {
      EXPECT_NE(errorOf(table, text).find(w.name + ": " + f.host_sets), std::string::npos) << errorOf(table, text);
      continue;
    }
    expectSame(f, readToml(table, text), want, text);
    ++read;
  }
  return read;
}
}  // namespace

TEST(SettingsToml, EveryFieldOfEveryGainsTableIsReadInTheRigsSpelling) {
  EXPECT_EQ(everyGainIsReadInItsFileSpelling(pidSettings()), 4);
  EXPECT_GE(everyGainIsReadInItsFileSpelling(adaptiveSlidingSettings()), 20);
  EXPECT_GE(everyGainIsReadInItsFileSpelling(cartesianAdaptiveSettings()), 25);
  EXPECT_GE(everyGainIsReadInItsFileSpelling(cartesianFlSettings()), 3);
  EXPECT_EQ(everyGainIsReadInItsFileSpelling(constantPressureSettings()), 1);
  EXPECT_GE(everyGainIsReadInItsFileSpelling(shapedLockedSettings()), 35);
}

// A gains struct that gains a field: the declaration's new line (in the file's ms) is all the
// rig's TOML reader needs to read it, convert it, check its bounds in the file's unit and list it.
namespace {
struct PidPlus : PidGains {
  double added = 0.004;  // the new gain [s]
};
settings::Entry<PidPlus> pidPart() {  // PidGains' own table, reached through the base
  return settings::detail::nestedVia<PidPlus, PidGains>("", [](PidPlus& s) -> PidGains& { return s; }, pidSettings(), "", {});
}
settings::Table<PidPlus> pidPlusTable(bool with_added) {
  using namespace settings;
  if (!with_added) return {pidPart()};
  return {pidPart(),
          number("added", &PidPlus::added, "s", closed(0.0, 0.1), "the new gain").inFile("added_ms", "ms", 1e-3)};
}
}  // namespace

TEST(SettingsToml, AFieldAddedToAGainsDeclarationIsReadInItsFileUnitAndListed) {
  const auto before = pidPlusTable(false), after = pidPlusTable(true);
  const std::string unknown = errorOf(before, "added_ms = 5\n");
  EXPECT_NE(unknown.find("added_ms: unknown key; expected one of: kp, ki, kd, velocity_cutoff_hz"), std::string::npos)
      << unknown;
  EXPECT_DOUBLE_EQ(readToml(after, "added_ms = 5\n").added, 5e-3);
  EXPECT_DOUBLE_EQ(readToml(after, "kp = [0.5, 0.25]\nadded_ms = 5\n").kp[1], 0.25);  // the old fields still read
  EXPECT_NE(errorOf(after, "added_ms = 150\n").find("added_ms: 150 ms exceeds its bound: must be in [0, 100] ms"),
            std::string::npos)
      << errorOf(after, "added_ms = 150\n");
  EXPECT_NE(errorOf(after, "typo = 1\n").find("expected one of: kp, ki, kd, velocity_cutoff_hz, p_max, rate_limit, added_ms"),
            std::string::npos)
      << errorOf(after, "typo = 1\n");
  EXPECT_NE(errorOf(after, "p_max = 1\n").find("p_max: set by the rig from its segments' p_max_bar"), std::string::npos);
}
