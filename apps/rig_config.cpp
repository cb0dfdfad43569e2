#include "rig_config.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "json_value.hpp"
#include "rig_setup.hpp"  // virtualRigConfig
#include "settings_toml.hpp"
#include "softgrip/control/controller_factory.hpp"
#include "softgrip/rt/realtime.hpp"

namespace softgrip::apps {

namespace {

// Reads typed values from a TOML table, remembering which keys were used so that unknown
// keys (usually typos) can be refused.
class Reader {
 public:
  Reader(const toml::table& t, std::string path, std::string file)
      : t_(t), path_(std::move(path)), file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& why, const toml::node* n = nullptr) const {
    const toml::source_region& src = n != nullptr ? n->source() : t_.source();
    std::ostringstream os;
    os << file_ << ":" << src.begin.line << ":" << src.begin.column << ": " << qualified(key) << ": " << why;
    throw ConfigError(os.str());
  }
  std::string qualified(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const toml::node* get(const std::string& key) {
    used_.insert(key);
    return t_.get(key);
  }
  double number(const std::string& key, double def, double lo = -INFINITY, double hi = INFINITY) {
    const toml::node* n = get(key);
    if (n == nullptr) return def;
    return toNumber(*n, key, lo, hi);
  }
  double requiredNumber(const std::string& key, double lo = -INFINITY, double hi = INFINITY) {
    const toml::node* n = get(key);
    if (n == nullptr) fail(key, "missing (required)");
    return toNumber(*n, key, lo, hi);
  }
  long long integer(const std::string& key, long long def, long long lo, long long hi) {
    const toml::node* n = get(key);
    if (n == nullptr) return def;
    const auto v = n->value<std::int64_t>();
    if (!n->is_integer() || !v) fail(key, std::string("expected an integer, got ") + typeName(*n), n);
    if (*v < lo || *v > hi) fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", n);
    return *v;
  }
  std::string string(const std::string& key, const std::string& def, std::initializer_list<const char*> allowed = {}) {
    return string(key, def, std::vector<std::string>(allowed.begin(), allowed.end()));
  }
  std::string string(const std::string& key, const std::string& def, const std::vector<std::string>& allowed) {
    const toml::node* n = get(key);
    if (n == nullptr) return def;
    if (!n->is_string()) fail(key, std::string("expected a string, got ") + typeName(*n), n);
    const std::string v = **n->as_string();
    if (!allowed.empty()) {
      std::string list;
      for (const std::string& a : allowed) {
        if (v == a) return v;
        list += std::string(list.empty() ? "" : ", ") + "\"" + a + "\"";
      }
      fail(key, "must be one of " + list + ", not \"" + v + "\"", n);
    }
    return v;
  }
  bool boolean(const std::string& key, bool def) {
    const toml::node* n = get(key);
    if (n == nullptr) return def;
    if (!n->is_boolean()) fail(key, std::string("expected true or false, got ") + typeName(*n), n);
    return **n->as_boolean();
  }
  /// A number for both segments, or an array of two numbers.
  Vec2 pair(const std::string& key, const Vec2& def, double lo = -INFINITY, double hi = INFINITY) {
    const toml::node* n = get(key);
    if (n == nullptr) return def;
    if (const toml::array* a = n->as_array()) {
      if (a->size() != 2) fail(key, "expected a number or an array of 2 numbers (one per segment), got " +
                                        std::to_string(a->size()) + " elements", n);
      return Vec2(toNumber(*a->get(0), key + "[0]", lo, hi), toNumber(*a->get(1), key + "[1]", lo, hi));
    }
    const double v = toNumber(*n, key, lo, hi);
    return Vec2(v, v);
  }
  Reader sub(const std::string& key, bool required = false) {
    const toml::node* n = get(key);
    if (n == nullptr) {
      if (required) fail(key, "missing table (required)");
      return Reader(empty_, qualified(key), file_);
    }
    if (!n->is_table()) fail(key, std::string("expected a table, got ") + typeName(*n), n);
    return Reader(*n->as_table(), qualified(key), file_);
  }
  /// Refuses keys nobody asked for.
  void finish() const {
    for (const auto& [k, v] : t_) {
      const std::string key(k.str());
      if (used_.count(key) == 0) fail(key, "unknown key", &v);
    }
  }
  const toml::table& table() const { return t_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  static const char* typeName(const toml::node& n) { return tomlTypeName(n); }
  double toNumber(const toml::node& n, const std::string& key, double lo, double hi) const {
    double v;
    if (n.is_floating_point()) v = **n.as_floating_point();
    else if (n.is_integer()) v = static_cast<double>(**n.as_integer());
    else fail(key, std::string("expected a number, got ") + typeName(n), &n);
    if (!std::isfinite(v)) fail(key, "must be finite", &n);
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << "must be in [" << lo << ", " << hi << "], got " << v;
      fail(key, os.str(), &n);
    }
    return v;
  }
  static inline const toml::table empty_{};
  const toml::table& t_;
  std::string path_, file_;
  std::set<std::string> used_;
};

// The names [controller] name may take: every controller of the control layer's one name
// table (controller_factory.hpp) that drives K = 1, canonical and alias; the gripper's is
// [gripper] controller.
std::vector<std::string> singleFingerControllerNames() {
  std::vector<std::string> out;
  for (const ControllerName& c : kControllerNames) {
    if (!c.drives(1)) continue;
    out.emplace_back(c.alias);
    if (std::string(c.name) != c.alias) out.emplace_back(c.name);
  }
  return out;
}

io::SensorChannel sensor(Reader& seg, const char* what, const char* unit, double lo_def, double hi_def) {
  io::SensorChannel c;
  c.channel = static_cast<int>(seg.integer(std::string(what) + "_channel", -1, 0, io::kMaxChannels - 1));
  if (c.channel < 0) seg.fail(std::string(what) + "_channel", "missing (required)");
  Reader r = seg.sub(what, true);
  c.offset_counts = r.requiredNumber("offset_counts");
  c.per_count = r.requiredNumber(std::string(unit) + "_per_count");
  if (c.per_count == 0) r.fail(std::string(unit) + "_per_count", "must be non-zero");
  c.min = r.number(std::string("min_") + unit, lo_def);
  c.max = r.number(std::string("max_") + unit, hi_def);
  if (!(c.min < c.max)) r.fail(std::string("min_") + unit, std::string("must be below max_") + unit);
  r.finish();
  return c;
}

// Two [[segment]] tables of `table` (the root's: finger 1; [gripper]'s: finger 2) into
// loop.segment[first], loop.segment[first + 1].
void readSegments(Reader& table, rt::RigLoopConfig& loop, int first = 0, int count = 2) {
  const std::string tables = "[[" + table.qualified("segment") + "]]";
  const std::string expected = count == 2 ? "two " + tables + " tables (upper, lower)"
                                          : std::to_string(count) + " " + tables + " tables";
  const toml::node* n = table.get("segment");
  if (n == nullptr) table.fail("segment", "missing: " + expected + " are required");
  const toml::array* arr = n->as_array();
  if (arr == nullptr || !arr->is_array_of_tables())
    table.fail("segment", "expected " + tables + " tables", n);
  if (int(arr->size()) != count)
    table.fail("segment", "expected exactly " + std::to_string(count) + " " + tables + " tables, got " +
                              std::to_string(arr->size()), n);
  for (int i = 0; i < count; ++i) {
    const std::string name = table.qualified("segment[" + std::to_string(i + 1) + "]");
    Reader seg(*arr->get(static_cast<std::size_t>(i))->as_table(), name, table.file());
    seg.string("name", "");
    io::SegmentCalibration& s = loop.segment[first + i];
    s.flex = sensor(seg, "flex", "rad", -M_PI, M_PI);
    s.pressure = sensor(seg, "pressure", "bar", -0.5, 3.0);
    s.valve.channel = static_cast<int>(seg.integer("valve_channel", -1, 0, io::kMaxChannels - 1));
    if (s.valve.channel < 0) seg.fail("valve_channel", "missing (required)");
    Reader v = seg.sub("valve", true);
    s.valve.counts_at_zero = v.number("counts_at_zero", 0.0, 0.0, 65535.0);
    s.valve.counts_per_bar = v.requiredNumber("counts_per_bar", 1e-9);
    s.valve.max_counts = static_cast<std::uint16_t>(v.integer("max_counts", 4095, 1, 65535));
    v.finish();
    s.p_max_bar = seg.requiredNumber("p_max_bar", 1e-9, 10.0);
    seg.finish();
    try {
      io::validate(s, name);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(table.file() + ": " + e.what());
    }
  }
}

// Segment j (0-based, of `segments`) shares no board channel with an earlier one; `key(i)`
// names segment i's table.
template <class Key>
void requireOwnChannels(const Reader& root, const rt::RigLoopConfig& loop, int segments, int first_checked, Key key) {
  const char* kinds[] = {"flex_channel", "pressure_channel", "valve_channel"};
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < segments; ++i)
      for (int j = std::max(i + 1, first_checked); j < segments; ++j) {
        auto ch = [k](const io::SegmentCalibration& s) {
          return k == 0 ? s.flex.channel : k == 1 ? s.pressure.channel : s.valve.channel;
        };
        if (ch(loop.segment[i]) == ch(loop.segment[j]))
          throw ConfigError(root.file() + ": " + key(j) + "." + kinds[k] + ": " + std::to_string(ch(loop.segment[j])) +
                            " is already " + key(i) + "'s (each segment needs its own board channel)");
      }
}

// [gripper.shaped_locked]: the preset ("default" unless given), the table's keys over it.
void readShapedLocked(Reader& g, GripperConfig& gc) {
  Reader sl = g.sub("shaped_locked");
  gc.preset = sl.string("preset", "default", shapedLockedPresetNames());
  gc.gains = *shapedLockedPreset(gc.preset);
  TomlSettingsReader<ShapedLockedGains>(shapedLockedSettings(), g.file(), sl.path())
      .alsoKnown({"preset"})
      .read(sl.table(), gc.gains);
}

// [gripper]: finger 2's segments, the frame, the controller and reference, the virtual rig's
// object. Its four segments must not share a channel (checked again by RigLoop).
void readGripper(Reader& root, RigConfig& c) {
  if (root.table().get("gripper") == nullptr) {
    root.get("gripper");  // (known key, absent)
    return;
  }
  Reader g = root.sub("gripper");
  c.gripper.present = true;
  c.gripper.base_separation = g.number("base_separation_mm", 200.0, 1.0, 2000.0) * 1e-3;
  c.gripper.controller = g.string("controller", c.gripper.controller, {"shaped-locked", "shaped_locked"});
  c.gripper.reference = g.string("reference", c.gripper.reference);
  c.gripper.finger2_params = g.string("finger2_params", "");
  c.gripper.object = g.boolean("object", true);
  c.gripper.q0_finger2 = g.pair("q0_finger2_rad", Vec2::Zero(), -M_PI, M_PI);
  c.gripper.start_pressure = g.pair("start_pressure_bar", c.gripper.start_pressure, 0.0, 10.0);
  Reader support = g.sub("support");
  TomlSettingsReader<SupportConfig>(supportSettings(), g.file(), support.path()).read(support.table(), c.gripper.support);
  try {
    c.gripper.support.validate();  // (the rule between its keys: return_at after remove_at)
  } catch (const InvalidRigConfig& e) {
    const toml::node& n = locate(support.table(), e.key().substr(e.key().find('.') + 1));
    std::ostringstream os;
    os << c.source << ":" << n.source().begin.line << ":" << n.source().begin.column << ": gripper."
       << std::string(e.what()).substr(std::string("GripperRigConfig: ").size());
    throw ConfigError(os.str());
  }
  readShapedLocked(g, c.gripper);
  readSegments(g, c.loop, 2);
  requireOwnChannels(root, c.loop, 4, 2, [](int s) {
    return s < 2 ? "segment[" + std::to_string(s + 1) + "]" : "gripper.segment[" + std::to_string(s - 1) + "]";
  });
  g.finish();
}

// [reference] (or one [[hand.reference]]): the bending-angle sine (or hold) of --reference config.
void readReferenceKeys(Reader& rf, ReferenceConfig& r) {
  r.kind = rf.string("kind", "sine", {"sine", "hold"});
  r.offset = rf.pair("offset_rad", r.offset, -M_PI, M_PI);
  r.amplitude = rf.pair("amplitude_rad", r.amplitude, 0.0, M_PI);
  r.omega = rf.pair("omega_rad_s", r.omega, 0.0, 1000.0);
  r.phase = rf.pair("phase_rad", r.phase, -2 * M_PI, 2 * M_PI);
  rf.finish();
}

void readReference(Reader& root, ReferenceConfig& r) {
  Reader rf = root.sub("reference");
  readReferenceKeys(rf, r);
}

// The K - 1 tables [[hand.<key>]] (fingers 2..K), or none: read(table reader, finger index 2..K).
template <class ReadOne>
void readFingerTables(Reader& h, const RigConfig& c, const char* key, ReadOne read) {
  const toml::node* n = h.get(key);
  if (n == nullptr) return;
  const std::string tables = "[[" + h.qualified(key) + "]]";
  const toml::array* arr = n->as_array();
  if (arr == nullptr || !arr->is_array_of_tables()) h.fail(key, "expected " + tables + " tables", n);
  const int count = c.hand.fingers - 1;
  if (int(arr->size()) != count)
    h.fail(key, "expected " + std::to_string(count) + " " + tables + " tables (fingers 2.." +
                    std::to_string(c.hand.fingers) + "), got " + std::to_string(arr->size()), n);
  for (int i = 0; i < count; ++i) {
    Reader rf(*arr->get(std::size_t(i))->as_table(), h.qualified(std::string(key) + "[" + std::to_string(i + 1) + "]"),
              h.file());
    read(rf);
  }
}

// A model file's path as written, relative to the rig file's folder; "" stays "".
std::string besideRigFile(const Reader& r, const std::string& path) {
  std::filesystem::path p(path);
  if (path.empty() || p.is_absolute()) return path;
  return (std::filesystem::path(r.file()).parent_path() / p).string();
}

// [hand]: the number of fingers, their controller, fingers 2..K's segments.
void readHand(Reader& root, RigConfig& c) {
  if (root.table().get("hand") == nullptr) {
    root.get("hand");  // (known key, absent)
    return;
  }
  Reader h = root.sub("hand");
  c.hand.present = true;
  c.hand.fingers = static_cast<int>(h.integer("fingers", 3, 2, rt::RigLoopConfig::kMaxSegments / 2));
  c.hand.controller = h.string("controller", c.hand.controller);
  const ControllerName* name = findController(c.hand.controller);
  if (name == nullptr)
    h.fail("controller", "unknown controller '" + c.hand.controller + "'; for K = " + std::to_string(c.hand.fingers) +
                             ": " + controllersFor(c.hand.fingers));
  try {
    requireFingers(*name, c.hand.fingers);  // the registry says which K each controller drives
  } catch (const std::invalid_argument& e) {
    h.fail("controller", e.what(), h.table().get("controller"));
  }
  readSegments(h, c.loop, 2, 2 * (c.hand.fingers - 1));
  requireOwnChannels(root, c.loop, 2 * c.hand.fingers, 2, [](int s) {
    return s < 2 ? "segment[" + std::to_string(s + 1) + "]" : "hand.segment[" + std::to_string(s - 1) + "]";
  });
  readFingerTables(h, c, "reference", [&](Reader& rf) {  // each over [reference]'s values
    ReferenceConfig r = c.reference;
    readReferenceKeys(rf, r);
    c.hand.references.push_back(r);
  });
  readFingerTables(h, c, "finger", [&](Reader& rf) {
    HandFingerConfig f;
    f.params = besideRigFile(rf, rf.string("params", ""));
    f.plant = besideRigFile(rf, rf.string("plant", ""));
    f.virtual_rig = c.virtual_rig.plant;
    f.virtual_rig.seed += std::uint64_t(c.hand.finger.size() + 1);
    Reader vr = rf.sub("virtual_rig");
    TomlSettingsReader<VirtualRigConfig>(virtualRigSettings(), vr.file(), rf.qualified("virtual_rig"))
        .refuse("sample_rate", "set by loop.rate_hz (the virtual rig samples at the loop rate)")
        .refuse("p_max", "set by the finger's segments' p_max_bar")
        .refuse("camera", "a hand's run reads no tips")
        .read(vr.table(), f.virtual_rig);
    rf.finish();
    c.hand.finger.push_back(f);
  });
  h.finish();
}

// The base and junction compliance [rad/(N m)] of a `softgrip identify-compliance --out` file
// (python/softgrip/compliance.py ComplianceResult.to_dict): "compliance" = [base, junction],
// "unit" = "rad/(N m)"; its other keys (standard errors, residuals, ...) are not needed here.
Vec2 complianceFromJson(const std::string& path) {
  const JsonValue root = readJsonFile(path, "the compliance file");
  auto fail = [&](const JsonValue& at, const std::string& key, const std::string& why) {
    throw ConfigError(path + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) + ": " + key + ": " + why);
  };
  if (root.type != JsonValue::Type::Object)
    fail(root, "(top level)", std::string("expected the object softgrip identify-compliance writes, got ") + root.typeName());
  if (const JsonValue* u = root.find("unit"); u != nullptr && (u->type != JsonValue::Type::String || u->string != "rad/(N m)"))
    fail(*u, "unit", "expected \"rad/(N m)\"");
  const JsonValue* c = root.find("compliance");
  if (c == nullptr) throw ConfigError(path + ": compliance: missing (required)");
  if (c->type != JsonValue::Type::Array || c->array.size() != 2)
    fail(*c, "compliance", "expected 2 numbers (base, junction 1: softgrip-rig drives a two-segment finger)");
  Vec2 out;
  for (int i = 0; i < 2; ++i) {
    const JsonValue& e = c->array[static_cast<std::size_t>(i)];
    const std::string key = "compliance[" + std::to_string(i) + "]";
    if (e.type != JsonValue::Type::Number) fail(e, key, std::string("expected a number, got ") + e.typeName());
    if (!std::isfinite(e.number) || e.number < 0.0 || e.number > 100.0)
      fail(e, key, "must be finite and in [0, 100] rad/(N m)");
    out[i] = e.number;
  }
  return out;
}

// compliance_rad_per_N_m = [base, junction] or compliance = "file.json" (relative to the
// rig file's directory), not both; neither: the observer does not see the force (0).
void readObserverCompliance(Reader& r, ControllerConfig& cc) {
  const bool keys = r.table().get("compliance_rad_per_N_m") != nullptr;  // read by the table
  const toml::node* file = r.get("compliance");
  Vec2& c = cc.cartesian_adaptive.observer.compliance;
  if (keys) cc.compliance_source = "keys";
  if (file == nullptr) return;
  if (keys) r.fail("compliance", "give compliance_rad_per_N_m or compliance (a file), not both", file);
  if (!file->is_string()) r.fail("compliance", "expected the path of a softgrip identify-compliance JSON file", file);
  std::filesystem::path p(**file->as_string());
  if (p.is_relative()) p = std::filesystem::path(r.file()).parent_path() / p;
  try {
    c = complianceFromJson(p.string());
  } catch (const ConfigError& e) {
    r.fail("compliance", e.what(), file);
  }
  cc.compliance_source = p.string();
}

// A [controller.NAME] table through its settings table (control/controller_settings.hpp).
template <class S>
TomlSettingsReader<S> gainsReader(const Reader& ct, const settings::Table<S>& table, const std::string& name) {
  return std::move(TomlSettingsReader<S>(table, ct.file(), ct.qualified(name)).segments(2));  // a two-segment finger
}

// [controller.cartesian_adaptive] over CartesianAdaptiveGains(); its compliance may also come
// from a file (compliance = "fit.json").
void readCartesianAdaptive(Reader& ct, ControllerConfig& cc) {
  Reader r = ct.sub("cartesian_adaptive");
  gainsReader(ct, cartesianAdaptiveSettings(), "cartesian_adaptive").alsoKnown({"compliance"}).read(r.table(),
                                                                                               cc.cartesian_adaptive);
  readObserverCompliance(r, cc);
}

// [controller.adaptive]: the preset now; the keys are checked now and applied over the
// preset's gains when the controller is built (makeController), as they override it.
void readAdaptive(Reader& ct, ControllerConfig& cc) {
  Reader a = ct.sub("adaptive");
  cc.adaptive_preset = a.string("preset", cc.adaptive_preset, {"normalised", "thesis"});
  const auto keys = gainsReader(ct, adaptiveSlidingSettings(), "adaptive").alsoKnown({"preset"});
  AdaptiveSlidingGains checked;
  keys.read(a.table(), checked);
  cc.adaptive_keys = [keys, t = a.table()](AdaptiveSlidingGains& g) { keys.read(t, g); };
}

// [controller]: the controller's name, the model's scale and each controller's table.
void readController(Reader& root, ControllerConfig& cc) {
  Reader ct = root.sub("controller");
  cc.name = ct.string("name", "adaptive", singleFingerControllerNames());
  cc.estimate_scale = ct.number("estimate_scale", 1.0, 0.05, 20.0);
  readAdaptive(ct, cc);
  gainsReader(ct, pidSettings(), "pid").read(ct.sub("pid").table(), cc.pid);
  gainsReader(ct, constantPressureSettings(), "constant").read(ct.sub("constant").table(), cc.constant);
  readCartesianAdaptive(ct, cc);
  gainsReader(ct, cartesianFlSettings(), "cartesian_fl").read(ct.sub("cartesian_fl").table(), cc.cartesian_fl);
  ct.finish();
}

// [virtual_rig]: the plant's settings from its table (plant/virtual_rig_config.hpp), and the
// app's own command_timeout_ms, q0_rad and finger (the plant's model file, relative to the rig
// file's folder as a compliance file is).
void readVirtualRig(Reader& root, RigConfig& c) {
  Reader vr = root.sub("virtual_rig");
  c.virtual_rig.command_timeout_s = vr.number("command_timeout_ms", 50.0, 1.0, 10000.0) * 1e-3;
  c.virtual_rig.q0 = vr.pair("q0_rad", Vec2::Zero(), -M_PI, M_PI);
  c.virtual_rig.finger = besideRigFile(vr, vr.string("finger", ""));
  TomlSettingsReader<VirtualRigConfig>(virtualRigSettings(), vr.file(), "virtual_rig")
      .alsoKnown({"command_timeout_ms", "q0_rad", "finger"})
      .refuse("sample_rate", "set by loop.rate_hz (the virtual rig samples at the loop rate)")
      .refuse("p_max", "set by the segments' p_max_bar (the virtual rig saturates at the larger)")
      // the keys before the table: each names its new form
      .renamed("flex_noise_rad", "flex_noise", 1.0)
      .renamed("pressure_noise_bar", "pressure_noise", 1.0)
      .renamed("flex_delay_ms", "flex_delay", 1e-3)
      .renamed("camera.rate_hz", "camera.rate", 1.0)
      .renamed("camera.latency_ms", "camera.latency", 1e-3)
      .renamed("camera.noise_mm", "camera.noise", 1e-3)
      .read(vr.table(), c.virtual_rig.plant);
}

// The rules between the virtual rig's keys (camera.rate <= the loop rate, ...), reported at
// the key that breaks them.
void checkVirtualRig(const toml::table& tbl, const RigConfig& c) {
  try {
    virtualRigConfig(c).validate();
  } catch (const InvalidRigConfig& e) {
    const toml::node* vr = tbl.get("virtual_rig");
    const toml::node& n = vr != nullptr && vr->is_table() ? locate(*vr->as_table(), e.key()) : tbl;
    std::string why = e.what();
    const std::string head = "VirtualRigConfig: ";
    if (why.rfind(head, 0) == 0) why = why.substr(head.size());  // "camera.rate must not ..."
    std::ostringstream os;
    os << c.source << ":" << n.source().begin.line << ":" << n.source().begin.column << ": virtual_rig." << why;
    throw ConfigError(os.str());
  }
}

// [transport]: the board's link.
void readTransport(Reader& root, RigConfig& c) {
  Reader tr = root.sub("transport", true);
  c.transport = tr.string("kind", "serial", {"serial", "can"});
  c.device = tr.string("device", c.device);
  c.baud = static_cast<int>(tr.integer("baud", c.baud, 1, 4000000));
  if (io::SerialTransport::baudConstant(c.baud) == 0) tr.fail("baud", "unsupported baud rate " + std::to_string(c.baud));
  c.can_interface = tr.string("interface", c.can_interface);
  tr.finish();
}

// [loop] and [safety]: the period, its real-time settings and the supervisor's limits.
void readLoop(Reader& root, RigConfig& c) {
  Reader lp = root.sub("loop");
  c.loop.rate_hz = lp.number("rate_hz", 1000.0, 1.0, 10000.0);
  c.realtime = lp.string("realtime", "try", {"enforce", "try", "ignore"});
  c.priority = static_cast<int>(lp.integer("priority", 80, 1, 99));
  c.cpu = static_cast<int>(lp.integer("cpu", -1, -1, 1023));
  lp.finish();

  Reader sf = root.sub("safety");
  c.loop.watchdog_s = sf.number("watchdog_ms", 20.0, 0.1, 10000.0) * 1e-3;
  c.loop.handshake_timeout_s = sf.number("handshake_timeout_ms", 1000.0, 1.0, 60000.0) * 1e-3;
  c.loop.rate_limit_bar_per_s = sf.number("rate_limit_bar_per_s", 20.0, 1e-6);
  c.loop.max_out_of_sequence = static_cast<int>(sf.integer("max_out_of_sequence", 10, 0, 1000000));
  sf.finish();
  if (c.loop.watchdog_s * c.loop.rate_hz < 2.0)
    throw ConfigError(root.file() + ": safety.watchdog_ms: must be at least two loop periods");
}

// [tip]: the fingertip stream and the Cartesian controllers' reference.
void readTip(Reader& root, RigConfig& c) {
  Reader tp = root.sub("tip");
  c.tip.source = tp.string("source", "none", {"none", "udp"});
  c.tip.bind = tp.string("bind", c.tip.bind);
  try {
    std::string host;
    int port = 0;
    io::parseHostPort(c.tip.bind, host, port);
  } catch (const std::invalid_argument& e) {
    tp.fail("bind", e.what(), tp.get("bind"));
  }
  c.tip.finger = static_cast<int>(tp.integer("finger", 0, 0, io::kTipFingers - 1));
  c.loop.tip_max_age_s = tp.number("max_age_ms", 100.0, 1.0, 10000.0) * 1e-3;
  c.loop.tip_on_stale = tp.string("on_stale", "vent", {"vent", "hold"}) == "hold"
                            ? rt::RigLoopConfig::TipStaleReaction::Hold
                            : rt::RigLoopConfig::TipStaleReaction::Vent;
  c.tip.reference = tp.string("reference", c.tip.reference);
  tp.finish();
}

}  // namespace

RigConfig loadRigConfig(const std::string& path) {
  toml::table tbl;
  try {
    tbl = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw ConfigError(os.str());
  }
  RigConfig c;
  c.source = path;
  Reader root(tbl, "", path);

  readTransport(root, c);
  readLoop(root, c);
  readSegments(root, c.loop);
  readController(root, c.controller);
  readReference(root, c.reference);
  Reader lg = root.sub("log");
  c.log_path = lg.string("path", "");
  lg.finish();
  readVirtualRig(root, c);
  readTip(root, c);
  readGripper(root, c);
  readHand(root, c);
  if (c.gripper.present && c.hand.present)
    throw ConfigError(root.file() + ": [hand] and [gripper] both fill the board's segments 3 onwards: keep one");

  root.finish();
  checkVirtualRig(tbl, c);
  return c;
}

bool isTipController(const std::string& name) {
  const ControllerName* c = findController(name);  // the control layer's one name table
  return c != nullptr && c->fingertip();
}

void applyReferenceArg(const std::string& arg, ReferenceConfig& ref) {
  if (arg == "config") return;
  if (arg == "hold") {
    ref.kind = "hold";
    return;
  }
  ref.kind = "sine";
  ref.phase.setZero();
  if (arg == "free") {
    ref.offset.setConstant(0.8), ref.amplitude.setConstant(0.4), ref.omega.setConstant(2.0);
  } else if (arg == "constrained") {
    ref.offset.setConstant(0.7), ref.amplitude.setConstant(0.3), ref.omega.setConstant(2.0);
  } else if (arg == "pid") {
    ref.offset.setConstant(0.8), ref.amplitude.setConstant(0.4), ref.omega.setConstant(3.0);
    ref.phase[1] = 1.57;
  } else if (arg.rfind("sine:", 0) == 0) {
    double v[4] = {0, 0, 0, 0};
    int n = 0;
    std::stringstream ss(arg.substr(5));
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (n == 4) throw ConfigError("--reference " + arg + ": at most 4 numbers");
      try {
        std::size_t used = 0;
        v[n] = std::stod(item, &used);
        if (used != item.size()) throw std::invalid_argument(item);
      } catch (const std::exception&) {
        throw ConfigError("--reference " + arg + ": '" + item + "' is not a number");
      }
      ++n;
    }
    if (n < 3) throw ConfigError("--reference " + arg + ": expected sine:OFFSET,AMPLITUDE,OMEGA[,PHASE2]");
    ref.offset.setConstant(v[0]), ref.amplitude.setConstant(v[1]), ref.omega.setConstant(v[2]);
    ref.phase[1] = v[3];
  } else {
    throw ConfigError("--reference " + arg +
                      ": expected config, hold, free, constrained, pid or sine:OFFSET,AMPLITUDE,OMEGA[,PHASE2]");
  }
}

}  // namespace softgrip::apps
