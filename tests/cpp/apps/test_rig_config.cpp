// rig.toml loading: the examples load, and every kind of bad value is refused with a
// message naming file:line:col and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "config_edit.hpp"
#include "rig_config.hpp"
#include "rig_setup.hpp"
#include "softgrip/control/adaptive_gain_presets.hpp"
#include "softgrip/control/adaptive_sliding_controller.hpp"
#include "softgrip/control/cartesian_adaptive_controller.hpp"
#include "softgrip/control/cartesian_fl_controller.hpp"
#include "softgrip/control/controller_factory.hpp"

using namespace softgrip::apps;

namespace {
using softgrip::apps::test::readFile;
const std::string kExample = std::string(SOFTGRIP_EXAMPLES_DIR) + "/rig.toml";

// Loads the example with one regex replacement; returns the error message ("" if none).
std::string errorWith(const std::string& pattern, const std::string& replacement) {
  return softgrip::apps::test::configErrorWith(kExample, pattern, replacement, "_bad_rig.toml");
}
}  // namespace

TEST(RigConfig, ExamplesLoadWithTheirDocumentedValues) {
  const RigConfig c = loadRigConfig(kExample);
  EXPECT_EQ(c.transport, "serial");
  EXPECT_EQ(c.device, "/tmp/softgrip-vrig");
  EXPECT_DOUBLE_EQ(c.loop.watchdog_s, 0.020);
  EXPECT_DOUBLE_EQ(c.loop.rate_hz, 1000.0);
  EXPECT_EQ(c.loop.segment[1].flex.channel, 1);
  EXPECT_DOUBLE_EQ(c.loop.segment[0].flex.per_count, 0.001);
  EXPECT_DOUBLE_EQ(c.loop.segment[0].valve.counts_per_bar, 1365);
  EXPECT_EQ(c.controller.name, "adaptive");
  EXPECT_DOUBLE_EQ(c.controller.pid.kd[1], 0.0005);
  EXPECT_DOUBLE_EQ(c.reference.offset[1], 0.8);
  const RigConfig b = loadRigConfig(std::string(SOFTGRIP_EXAMPLES_DIR) + "/rig_serial_board.toml");
  EXPECT_EQ(b.device, "/dev/ttyACM0");
  EXPECT_EQ(b.realtime, "enforce");
  EXPECT_DOUBLE_EQ(b.reference.phase[1], 1.57);
}

TEST(RigConfig, WrongTypeNamesFileLineColumnAndKey) {
  const std::string e = errorWith("watchdog_ms = 20", "watchdog_ms = \"20\"");
  EXPECT_NE(e.find("bad_rig.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find("safety.watchdog_ms: expected a number, got a string"), std::string::npos) << e;
  EXPECT_TRUE(std::regex_search(e, std::regex(R"(bad_rig\.toml:\d+:\d+: )"))) << e;
}

TEST(RigConfig, OutOfRangeAndBadChoicesAreRefusedByKey) {
  EXPECT_NE(errorWith("rate_hz = 1000", "rate_hz = 0").find("loop.rate_hz: must be in [1, 10000], got 0"),
            std::string::npos);
  EXPECT_NE(errorWith("realtime = \"try\"", "realtime = \"always\"").find("loop.realtime: must be one of"),
            std::string::npos);
  EXPECT_NE(errorWith("kind = \"serial\"", "kind = \"usb\"").find("transport.kind: must be one of"), std::string::npos);
  EXPECT_NE(errorWith("baud = 1000000", "baud = 12345").find("transport.baud: unsupported baud rate 12345"),
            std::string::npos);
  EXPECT_NE(errorWith("watchdog_ms = 20", "watchdog_ms = 1").find("safety.watchdog_ms: must be at least two loop periods"),
            std::string::npos);
}

TEST(RigConfig, CalibrationErrorsNameTheSegmentKey) {
  EXPECT_NE(errorWith("rad_per_count = 0.001", "rad_per_count = 0").find("segment[1].flex.rad_per_count: must be non-zero"),
            std::string::npos);
  EXPECT_NE(errorWith("flex_channel = 1", "flex_channel = 16").find("segment[2].flex_channel: must be in [0, 15]"),
            std::string::npos);
  EXPECT_NE(errorWith("counts_per_bar = 1365", "counts_per_bar = -3").find("segment[1].valve.counts_per_bar: must be in"),
            std::string::npos);
  const std::string e = errorWith("p_max_bar = 2.0", "p_max_bar = 3.5");
  EXPECT_NE(e.find("segment[1].p_max_bar: exceeds what the valve can be commanded"), std::string::npos) << e;
  EXPECT_NE(errorWith("pressure = \\{ offset_counts = 400, ", "pressure = { ").find("segment[1].pressure.offset_counts: missing"),
            std::string::npos);
}

TEST(RigConfig, UnknownKeysAndMissingTablesAreRefused) {
  EXPECT_NE(errorWith("watchdog_ms = 20", "watchdog_msec = 20").find("safety.watchdog_msec: unknown key"),
            std::string::npos);
  EXPECT_NE(errorWith("\\[transport\\]", "[transprt]").find("transport: missing table (required)"), std::string::npos);
  const std::string e = errorWith("\\[\\[segment\\]\\]\nname = \"lower\"", "[notsegment]\nname = \"lower\"");
  EXPECT_NE(e.find("expected exactly 2 [[segment]] tables, got 1"), std::string::npos) << e;
  EXPECT_NE(errorWith("Kv = 0.002", "Kv = [0.002, 0.1, 3]").find("controller.adaptive.Kv: expected a number or an array of 2"),
            std::string::npos);
}

TEST(RigConfig, SyntaxErrorsCarryTheirPosition) {
  const std::string e = errorWith("rate_hz = 1000", "rate_hz = = 1000");
  EXPECT_TRUE(std::regex_search(e, std::regex(R"(bad_rig\.toml:\d+:\d+: )"))) << e;
}

TEST(RigConfig, ReferenceArgumentsSetTheThesisReferences) {
  ReferenceConfig r;
  applyReferenceArg("pid", r);
  EXPECT_DOUBLE_EQ(r.omega[0], 3.0);
  EXPECT_DOUBLE_EQ(r.phase[1], 1.57);
  applyReferenceArg("sine:0.7,0.3,2", r);
  EXPECT_DOUBLE_EQ(r.offset[0], 0.7);
  EXPECT_DOUBLE_EQ(r.phase[1], 0.0);
  EXPECT_THROW(applyReferenceArg("sine:0.7,x,2", r), ConfigError);
  EXPECT_THROW(applyReferenceArg("zigzag", r), ConfigError);
}

TEST(RigConfig, ForceGainIsANonNegativeNumberOrPair) {
  const std::string neg = errorWith(R"(force_gain = 3\.0)", "force_gain = -1.0");
  EXPECT_NE(neg.find("controller.adaptive.force_gain"), std::string::npos) << neg;
  const std::string text = errorWith(R"(force_gain = 3\.0)", "force_gain = \"high\"");
  EXPECT_NE(text.find("controller.adaptive.force_gain"), std::string::npos) << text;
  EXPECT_EQ(errorWith(R"(force_gain = 3\.0)", "force_gain = [2.0, 4.0]"), "");
}

TEST(RigConfig, VirtualRigSensorChainKeysReachTheVirtualRigAndAreChecked) {
  // bounds from the settings table (plant/virtual_rig_config.hpp): flex_order in [1, 4], flex_delay in [0, 0.1] s
  EXPECT_NE(errorWith("q0_rad = \\[0.0, 0.0\\]", "q0_rad = [0.0, 0.0]\nflex_order = 5")
                .find("virtual_rig.flex_order: 5 must be an integer in [1, 4]"),
            std::string::npos);
  EXPECT_NE(errorWith("q0_rad = \\[0.0, 0.0\\]", "q0_rad = [0.0, 0.0]\nflex_delay = -0.001")
                .find("virtual_rig.flex_delay: -0.001 s must be in [0, 0.1] s"),
            std::string::npos);
  std::string text = readFile(kExample);
  text = std::regex_replace(text, std::regex("q0_rad = \\[0.0, 0.0\\]"), "q0_rad = [0.0, 0.0]\nflex_order = 3\nflex_delay = 0.0045");
  const std::string path = ::testing::TempDir() + "chain_rig.toml";
  std::ofstream(path) << text;
  const softgrip::VirtualRigConfig v = virtualRigConfig(loadRigConfig(path));
  EXPECT_EQ(v.flex_order, 3);
  EXPECT_DOUBLE_EQ(v.flex_delay, 0.0045);
}

TEST(RigConfig, VirtualRigTakesEveryKeyOfThePlantsTable) {
  std::string text = readFile(kExample);
  text = std::regex_replace(text, std::regex("q0_rad = \\[0.0, 0.0\\]"),
                            "q0_rad = [0.0, 0.0]\ntime_constant = [0.02, 0.04]\nintegrator = \"rk4\"");
  text = std::regex_replace(text, std::regex("\n\\[tip\\]"), "\n[virtual_rig.obstacle]\nstiffness = 350.0\npoint = [0.05, 0.01]\n\n[tip]");
  const std::string path = ::testing::TempDir() + "table_rig.toml";
  std::ofstream(path) << text;
  const softgrip::VirtualRigConfig v = virtualRigConfig(loadRigConfig(path));
  EXPECT_EQ(v.time_constant, (std::vector<double>{0.02, 0.04}));
  EXPECT_EQ(v.integrator, softgrip::Method::Rk4);
  EXPECT_TRUE(v.obstacle.enabled);  // giving the obstacle's table enables it
  EXPECT_DOUBLE_EQ(v.obstacle.stiffness, 350.0);
  EXPECT_DOUBLE_EQ(v.obstacle.point.y(), 0.01);
  EXPECT_DOUBLE_EQ(v.sample_rate, 1000.0);  // from [loop]
}

TEST(RigConfig, VirtualRigKeysRefusedNameTheNewFormOrTheKnownKeys) {
  const std::string old = errorWith("q0_rad = \\[0.0, 0.0\\]", "q0_rad = [0.0, 0.0]\nflex_delay_ms = 4.5");
  EXPECT_NE(old.find("virtual_rig.flex_delay_ms: renamed: write virtual_rig.flex_delay = 0.0045 (s)"), std::string::npos) << old;
  const std::string cam = errorWith("drop_probability = 0.0", "drop_probability = 0.0\nnoise_mm = 0.2");
  EXPECT_NE(cam.find("virtual_rig.camera.noise_mm: renamed: write virtual_rig.camera.noise = 0.0002 (m)"), std::string::npos) << cam;
  const std::string rate = errorWith("q0_rad = \\[0.0, 0.0\\]", "q0_rad = [0.0, 0.0]\nsample_rate = 500");
  EXPECT_NE(rate.find("virtual_rig.sample_rate: set by loop.rate_hz"), std::string::npos) << rate;
  const std::string typo = errorWith("q0_rad = \\[0.0, 0.0\\]", "q0_rad = [0.0, 0.0]\nflex_nosie = 0.1");
  EXPECT_NE(typo.find("virtual_rig.flex_nosie: unknown key; expected one of: "), std::string::npos) << typo;
  EXPECT_NE(typo.find("flex_noise"), std::string::npos) << typo;
  EXPECT_NE(typo.find("command_timeout_ms"), std::string::npos) << typo;
  const std::string sub = errorWith("drop_probability = 0.0", "drop_probability = 0.0\nlatnecy = 0.1");
  EXPECT_NE(sub.find("virtual_rig.camera.latnecy: unknown key; expected one of: enabled, rate, latency"), std::string::npos) << sub;
  // file:line:col of the value: the camera table starts on the line of enabled = false
  EXPECT_NE(errorWith("latency = 0.025", "latency = \"soon\"").find("virtual_rig.camera.latency: expected a number, got a string"),
            std::string::npos);
}

TEST(RigConfig, VirtualRigCrossKeyRulesPointAtTheKey) {
  // camera.rate <= sample_rate (= loop.rate_hz) is validate()'s, reported at camera.rate's line
  std::string text = readFile(kExample);
  text = std::regex_replace(text, std::regex("enabled = false              # also on"), "enabled = true # also on");
  text = std::regex_replace(text, std::regex("rate = 60  "), "rate = 2000");
  const std::string path = ::testing::TempDir() + "fast_camera.toml";
  std::ofstream(path) << text;
  int line = 0, no = 0;
  for (std::istringstream in(text); std::getline(in, text);) {
    ++no;
    if (text.rfind("rate = 2000", 0) == 0) line = no;
  }
  ASSERT_GT(line, 0);
  try {
    loadRigConfig(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(":" + std::to_string(line) + ":"), std::string::npos) << m;
    EXPECT_NE(m.find("virtual_rig.camera.rate must not exceed sample_rate"), std::string::npos) << m;
  }
}

TEST(RigConfig, TipSectionLoadsAndIsChecked) {
  const RigConfig c = loadRigConfig(kExample);
  EXPECT_EQ(c.tip.source, "none");
  EXPECT_EQ(c.tip.bind, "127.0.0.1:47000");
  EXPECT_DOUBLE_EQ(c.loop.tip_max_age_s, 0.100);
  EXPECT_EQ(c.loop.tip_on_stale, softgrip::rt::RigLoopConfig::TipStaleReaction::Vent);
  EXPECT_FALSE(c.virtual_rig.plant.camera.enabled);
  EXPECT_NE(errorWith("on_stale = \"vent\"", "on_stale = \"ignore\"").find("tip.on_stale: must be one of \"vent\", \"hold\""),
            std::string::npos);
  EXPECT_NE(errorWith("bind = \"127.0.0.1:47000\"", "bind = \"127.0.0.1\"").find("tip.bind: '127.0.0.1': expected HOST:PORT"),
            std::string::npos);
  EXPECT_NE(errorWith("max_age_ms = 100", "max_age_ms = 0").find("tip.max_age_ms: must be in [1, 10000]"),
            std::string::npos);
  EXPECT_NE(errorWith("source = \"none\"", "source = \"none\"\nsoruce = \"udp\"").find("tip.soruce: unknown key"),
            std::string::npos);
  EXPECT_NE(errorWith("latency = 0.025", "latency = -1").find("virtual_rig.camera.latency: -1 s must be in [0, 1] s"),
            std::string::npos);
}

TEST(RigConfig, TipReferencesByName) {
  // ellipse:CX,CY,AX,AY,W is x = CX + AX sin(W t), y = CY + AY sin(W t + pi/2)
  const auto e = makeTipReference("ellipse:0.06,0.11,0.004,0.003,2");
  const softgrip::TipReference r = e->at(0.3);
  EXPECT_NEAR(r.x[0], 0.06 + 0.004 * std::sin(0.6), 1e-15);
  EXPECT_NEAR(r.x[1], 0.11 + 0.003 * std::cos(0.6), 1e-15);
  EXPECT_NEAR(r.dx[0], 0.008 * std::cos(0.6), 1e-15);
  // thesis-6 as printed in chapter 6: x_d = 62 + 33 sin t mm, y_d = 113 + 26.5 sin(t + 1.57) mm
  const softgrip::TipReference t = makeTipReference("thesis-6")->at(1.0);
  EXPECT_NEAR(t.x[0], 0.062 + 0.033 * std::sin(1.0), 1e-12);
  EXPECT_NEAR(t.x[1], 0.113 + 0.0265 * std::sin(1.0 + 1.57), 1e-12);
  EXPECT_THROW(makeTipReference("ellipse:1,2,3"), ConfigError);
  EXPECT_THROW(makeTipReference("ellipse:1,2,3,4,x"), ConfigError);
  EXPECT_THROW(makeTipReference("circle"), ConfigError);
  const RigConfig c = loadRigConfig(kExample);
  EXPECT_EQ(makeTipController(c, "cartesian-adaptive")->name(), "cartesian_adaptive");
  EXPECT_EQ(makeTipController(c, "cartesian-fl")->name(), "cartesian_fl");
  EXPECT_THROW(makeTipController(c, "adaptive"), ConfigError);
  // The two-finger controller is in the name table, but the rig drives one finger: refused
  // with that reason, not as an unknown name.
  try {
    makeController(c, "shaped-locked");
    ADD_FAILURE() << "shaped-locked built for one finger";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controller 'shaped-locked' drives K = 2, not K = 1; for K = 1: pid, adaptive_sliding"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(makeTipController(c, "shaped-locked"), ConfigError);
}

namespace {
std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}
std::string tipPathError(const std::string& text) {
  try {
    makeTipReference("csv:" + writeTemp("bad_tip_path.csv", text));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(RigConfig, TipPathFromCsvPassesThroughItsSamples) {
  // a straight line at constant speed: the natural spline through it is the line itself
  const std::string path =
      writeTemp("tip_path.csv", "comment,t,y,x\na,0,0.10,0.05\nb,1,0.12,0.06\nc,2,0.14,0.07\n\n");
  const auto ref = makeTipReference("csv:" + path);
  for (double t : {0.0, 0.5, 1.0, 1.7, 2.0}) {
    const softgrip::TipReference r = ref->at(t);
    EXPECT_NEAR(r.x[0], 0.05 + 0.01 * t, 1e-12) << t;  // columns found by name, not position
    EXPECT_NEAR(r.x[1], 0.10 + 0.02 * t, 1e-12) << t;
    if (t > 0.0 && t < 2.0) EXPECT_NEAR(r.dx[0], 0.01, 1e-12) << t;  // (the ends hold: rate 0)
  }
  EXPECT_NE(tipPathError("t,x\n0,1\n1,2\n").find("bad_tip_path.csv:1: no column 'y'"), std::string::npos);
  EXPECT_NE(tipPathError("t,x,y\n0,1,2\n1,abc,3\n").find("bad_tip_path.csv:3:2: 'abc' is not a finite number (column 'x')"),
            std::string::npos);
  EXPECT_NE(tipPathError("t,x,y\n0,1,2\n0,1,3\n").find("bad_tip_path.csv:3:1: t must increase strictly"),
            std::string::npos);
  EXPECT_NE(tipPathError("t,x,y\n0,1,2\n1,2\n").find("bad_tip_path.csv:3: 2 fields, expected 3"), std::string::npos);
  EXPECT_NE(tipPathError("t,x,y\n0,1,2\n").find("at least 2 samples"), std::string::npos);
  EXPECT_NE(tipPathError("t,x,y\n0,1,nan\n1,2,3\n").find("'nan' is not a finite number (column 'y')"), std::string::npos);
}

// The adaptive controller's composite-law and valve-lag keys reach the controller; a lag out of
// range is refused by key.
TEST(RigConfig, AdaptiveValveLagAndCompositeKeysReachTheController) {
  std::string text = readFile(kExample);
  text = std::regex_replace(text, std::regex("Kv = 0.002"),
                            "Kv = 0.002\nvalve_lag_ms = [30, 60]\nestimate_valve_lag = false\ncomposite_weight = 0",
                            std::regex_constants::format_first_only);
  const std::string path = ::testing::TempDir() + "adaptive_lag_rig.toml";
  std::ofstream(path) << text;
  const RigConfig c = loadRigConfig(path);
  auto ctrl = makeController(c, "adaptive");
  const auto* a = dynamic_cast<const softgrip::AdaptiveSlidingControllerT<2>*>(ctrl.get());
  ASSERT_NE(a, nullptr);
  EXPECT_DOUBLE_EQ(a->valveLag()[0], 0.030);
  EXPECT_DOUBLE_EQ(a->valveLag()[1], 0.060);
  // the example's defaults: the normalised preset's 50 ms start
  auto plain = makeController(loadRigConfig(kExample), "adaptive");
  EXPECT_DOUBLE_EQ(dynamic_cast<const softgrip::AdaptiveSlidingControllerT<2>&>(*plain).valveLag()[0], 0.05);
  const std::string e = errorWith("Kv = 0.002", "Kv = 0.002\nvalve_lag_ms = -5");
  EXPECT_NE(e.find("controller.adaptive.valve_lag_ms"), std::string::npos) << e;
}

TEST(RigConfig, ControllerNameTakesEverySingleFingerControllerOfTheNameTable) {
  // the control layer's table (controller_factory.hpp) is the list: a new controller there is
  // accepted here with no edit, and a gripper controller is not a [controller] name
  int seen = 0;
  for (const softgrip::ControllerName& c : softgrip::kControllerNames) {
    for (const std::string name : {std::string(c.name), std::string(c.alias)}) {
      if (name == "adaptive") {  // the example's own: loads (ExamplesLoadWithTheirDocumentedValues)
        ++seen;
        continue;
      }
      const std::string e = errorWith("name = \"adaptive\"", "name = \"" + name + "\"");
      if (c.space == softgrip::ReferenceSpace::Gripper) {
        EXPECT_NE(e.find("controller.name: must be one of"), std::string::npos) << name << ": " << e;
      } else {
        EXPECT_EQ(e, "") << name;
        ++seen;
      }
    }
  }
  EXPECT_GE(seen, 10);  // 5 single-finger controllers, each by name and alias
}

namespace {
// The example with a [controller.cartesian_adaptive] / [controller.cartesian_fl] table
// appended after [controller.constant] (so that its keys land in [controller]'s subtables).
std::string withCartesianTables(const std::string& tables, const std::string& name) {
  std::string text = readFile(kExample);
  text = std::regex_replace(text, std::regex(R"(\[reference\])"), tables + "\n[reference]",
                            std::regex_constants::format_first_only);
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string cartesianError(const std::string& tables) {
  try {
    loadRigConfig(withCartesianTables(
        tables, std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_cart.toml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// A few periods of the controller from rest at q = (0.9, 1.1) on a fixed camera tip: the
// commanded pressures (every gain moves them).
std::vector<double> commands(softgrip::TipControllerT<2>& c) {
  softgrip::MeasurementT<2> m;
  m.q = softgrip::Vec2(0.9, 1.1);
  m.dq.setZero();
  m.p.setZero();
  m.tips[0].valid = true;
  m.tips[0].x = softgrip::Vec2(0.07, 0.11);
  m.tips[0].t = 0.0;
  c.reset(m);
  auto ref = makeTipReference("reachable");
  std::vector<double> out;
  for (int k = 0; k < 200; ++k) {
    m.t = 1e-3 * k;
    if (k % 17 == 0) {  // a 60 Hz camera 25 ms late, its tip drifting
      m.tips[0].x = softgrip::Vec2(0.07 + 1e-5 * k, 0.11);
      m.tips[0].t = m.t - 0.025;
      ++m.tips[0].seq;
    }
    const softgrip::Vec2& p = c.step(1e-3, m, ref->at(m.t));
    out.push_back(p[0]);
    out.push_back(p[1]);
  }
  return out;
}
}  // namespace

// Every key of [controller.cartesian_adaptive] reaches the gains; the controller the rig builds
// from them commands bit for bit what one built directly from those gains does (and not what
// the defaults do).
TEST(RigConfig, CartesianAdaptiveKeysReachTheController) {
  const RigConfig d = loadRigConfig(kExample);  // no table: today's defaults
  const softgrip::CartesianAdaptiveGains def;
  EXPECT_EQ(d.controller.cartesian_adaptive.Kp, def.Kp);
  EXPECT_EQ(d.controller.cartesian_adaptive.lambda, def.lambda);
  EXPECT_EQ(d.controller.cartesian_adaptive.observer.compliance, def.observer.compliance);
  EXPECT_EQ(d.controller.cartesian_adaptive.load_observer, def.load_observer);
  EXPECT_EQ(d.controller.compliance_source, "");
  const RigConfig c = loadRigConfig(withCartesianTables(
      "[controller.cartesian_adaptive]\nKp = 3.5\nKv = 0.4\nlambda = 6\nforce_gain = [1.5, 2.5]\n"
      "force_limit_N = 0.7\nload_observer = true\ncompliance_rad_per_N_m = [2.1, 3.2]\n"
      "camera_noise_mm = 0.3\ntiming_noise_ms = 12\njump_gate = 20\nangle_lag_ms = 5.3\nvelocity_cutoff_hz = 25\nsingularity_damping_mm = 4\n"
      "[controller.cartesian_fl]\nlambda = 9\nvelocity_cutoff_hz = 30\nsingularity_damping_mm = 6\n",
      "cartesian_keys_rig.toml"));
  const softgrip::CartesianAdaptiveGains& g = c.controller.cartesian_adaptive;
  EXPECT_EQ(g.Kp, 3.5);
  EXPECT_EQ(g.Kv, 0.4);
  EXPECT_EQ(g.lambda, 6.0);
  ASSERT_EQ(g.force_gain.size(), 2);
  EXPECT_EQ(g.force_gain[0], 1.5);
  EXPECT_EQ(g.force_gain[1], 2.5);
  EXPECT_EQ(g.force_limit, 0.7);
  EXPECT_EQ(g.observer.compliance, softgrip::Vec2(2.1, 3.2));
  EXPECT_DOUBLE_EQ(g.observer.camera_noise, 3e-4);
  EXPECT_DOUBLE_EQ(g.observer.timing_noise, 12e-3);
  EXPECT_EQ(g.observer.jump_gate, 20.0);
  EXPECT_DOUBLE_EQ(g.angle_lag, 5.3e-3);
  EXPECT_EQ(g.velocity_cutoff_hz, 25.0);
  EXPECT_DOUBLE_EQ(g.singularity_damping, 4e-3);
  EXPECT_EQ(c.controller.compliance_source, "keys");
  EXPECT_EQ(c.controller.cartesian_fl.lambda, 9.0);
  EXPECT_EQ(c.controller.cartesian_fl.velocity_cutoff_hz, 30.0);
  EXPECT_DOUBLE_EQ(c.controller.cartesian_fl.singularity_damping, 6e-3);

  // the rig's controller against one built here from the expected gains (the rig's p_max
  // and slope limit, the thesis model x estimate_scale 1)
  softgrip::CartesianAdaptiveGains expect = g;
  expect.p_max = 2.0;
  expect.rate_limit = c.loop.rate_limit_bar_per_s;
  softgrip::CartesianAdaptiveController2 direct(softgrip::FingerModelT<2>::thesis(), expect);
  auto rig = makeTipController(c, "cartesian-adaptive");
  auto dflt = makeTipController(d, "cartesian-adaptive");
  const std::vector<double> want = commands(direct);
  EXPECT_EQ(commands(*rig), want);
  EXPECT_NE(commands(*dflt), want);
  softgrip::CartesianFlGains fl = c.controller.cartesian_fl;
  fl.p_max = 2.0;
  fl.rate_limit = c.loop.rate_limit_bar_per_s;
  softgrip::CartesianFlController2 fl_direct(softgrip::FingerModelT<2>::thesis(), fl);
  auto fl_rig = makeTipController(c, "cartesian-fl");
  EXPECT_EQ(commands(*fl_rig), commands(fl_direct));
  EXPECT_NE(commands(*makeTipController(d, "cartesian-fl")), commands(fl_direct));
}

TEST(RigConfig, CartesianBadValuesAreRefusedByKey) {
  struct Case { const char* table; const char* expect; };
  const Case cases[] = {
      {"[controller.cartesian_adaptive]\nKp = -1", "controller.cartesian_adaptive.Kp: -1 N/m must be in [0, 10000] N/m"},
      {"[controller.cartesian_adaptive]\nlambda = \"5\"", "controller.cartesian_adaptive.lambda: expected a number"},
      {"[controller.cartesian_adaptive]\nforce_gain = [1, 2, 3]", "controller.cartesian_adaptive.force_gain: expected a number or an array of 2"},
      {"[controller.cartesian_adaptive]\nforce_limit_N = -0.1", "controller.cartesian_adaptive.force_limit_N: -0.1 N must be in [0, 100] N"},
      {"[controller.cartesian_adaptive]\nload_observer = 1", "controller.cartesian_adaptive.load_observer: expected true or false"},
      {"[controller.cartesian_adaptive]\ncompliance_rad_per_N_m = [2, -3]", "controller.cartesian_adaptive.compliance_rad_per_N_m[1]: -3 rad/(N m) must be in [0, 100]"},
      {"[controller.cartesian_adaptive]\nangle_lag_ms = 2000", "controller.cartesian_adaptive.angle_lag_ms: 2000 ms exceeds its bound: must be in [0, 1000] ms"},
      {"[controller.cartesian_adaptive]\ntiming_noise_ms = -1", "controller.cartesian_adaptive.timing_noise_ms: -1 ms must be in [0, 1000] ms"},
      {"[controller.cartesian_adaptive]\njump_gate = 0", "controller.cartesian_adaptive.jump_gate: 0 must be in"},
      {"[controller.cartesian_adaptive]\nvelocity_cutoff_hz = 0", "controller.cartesian_adaptive.velocity_cutoff_hz: 0 Hz must be in"},
      {"[controller.cartesian_adaptive]\nkp = 2", "controller.cartesian_adaptive.kp: unknown key"},
      {"[controller.cartesian_adaptive]\ncompliance = 2", "controller.cartesian_adaptive.compliance: expected the path"},
      {"[controller.cartesian_adaptive]\ncompliance = \"x.json\"\ncompliance_rad_per_N_m = [1, 1]",
       "controller.cartesian_adaptive.compliance: give compliance_rad_per_N_m or compliance (a file), not both"},
      {"[controller.cartesian_adaptive]\ncompliance = \"no_such_compliance.json\"",
       "no_such_compliance.json: cannot read the compliance file"},
      {"[controller.cartesian_fl]\nlambda = -2", "controller.cartesian_fl.lambda: -2 1/s must be in [0, "},
      {"[controller.cartesian_fl]\nKp = 2", "controller.cartesian_fl.Kp: unknown key"},
  };
  for (const Case& k : cases) {
    const std::string e = cartesianError(k.table);
    EXPECT_NE(e.find(k.expect), std::string::npos) << k.table << "\n -> " << e;
    EXPECT_TRUE(std::regex_search(e, std::regex(R"(_cart\.toml:\d+:\d+: )"))) << e;
  }
}

// compliance = "file.json": the output of `softgrip identify-compliance --out` (its keys as
// python/softgrip/compliance.py ComplianceResult.to_dict writes them), relative to the rig file.
TEST(RigConfig, CartesianComplianceFromAnIdentifyComplianceFile) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "fit_compliance.json")
      << "{\n  \"compliance\": [\n    2.03,\n    2.96\n  ],\n  \"std_error\": [0.04, 0.05],\n"
         "  \"joints\": [\"base\", \"junction 1\"],\n  \"unit\": \"rad/(N m)\",\n"
         "  \"covariance\": [[0.0016, 0.0], [0.0, 0.0025]],\n  \"residual_rms_m\": 0.0002,\n"
         "  \"rigid_residual_rms_m\": 0.004,\n  \"noise_std_m\": 0.0002,\n  \"samples\": 24,\n"
         "  \"source\": \"loadcell.csv\",\n  \"warnings\": []\n}\n";
  const RigConfig c = loadRigConfig(withCartesianTables(
      "[controller.cartesian_adaptive]\ncompliance = \"fit_compliance.json\"\n", "compliance_file_rig.toml"));
  EXPECT_EQ(c.controller.cartesian_adaptive.observer.compliance, softgrip::Vec2(2.03, 2.96));
  EXPECT_NE(c.controller.compliance_source.find("fit_compliance.json"), std::string::npos);

  // a file for a three-segment finger, a wrong unit, a negative value: refused with the
  // file's position and the rig key
  std::ofstream(dir + "three_compliance.json") << "{\"compliance\": [1, 2, 3], \"unit\": \"rad/(N m)\"}";
  std::string e = cartesianError("[controller.cartesian_adaptive]\ncompliance = \"three_compliance.json\"");
  EXPECT_NE(e.find("controller.cartesian_adaptive.compliance: "), std::string::npos) << e;
  EXPECT_NE(e.find("three_compliance.json:1:16: compliance: expected 2 numbers"), std::string::npos) << e;
  std::ofstream(dir + "unit_compliance.json") << "{\"compliance\": [1, 2], \"unit\": \"rad/N\"}";
  e = cartesianError("[controller.cartesian_adaptive]\ncompliance = \"unit_compliance.json\"");
  EXPECT_NE(e.find("unit_compliance.json:1:32: unit: expected \"rad/(N m)\""), std::string::npos) << e;
  std::ofstream(dir + "neg_compliance.json") << "{\"compliance\": [1, -2]}";
  e = cartesianError("[controller.cartesian_adaptive]\ncompliance = \"neg_compliance.json\"");
  EXPECT_NE(e.find("neg_compliance.json:1:20: compliance[1]: must be finite and in [0, 100]"), std::string::npos) << e;
}

namespace {
// A joint controller's commands over 50 periods of a sine, from rest at q = (0.3, 0.4).
std::vector<double> jointCommands(softgrip::ControllerT<2>& c) {
  softgrip::MeasurementT<2> m;
  m.q = softgrip::Vec2(0.3, 0.4);
  m.dq.setZero();
  m.p = softgrip::Vec2(0.2, 0.3);
  m.has_p = true;
  c.reset(m);
  std::vector<double> out;
  for (int k = 0; k < 50; ++k) {
    m.t = 1e-3 * k;
    softgrip::ReferenceT<2> r;
    r.q = softgrip::Vec2::Constant(0.8 + 0.4 * std::sin(2.0 * m.t));
    r.dq = softgrip::Vec2::Constant(0.8 * std::cos(2.0 * m.t));
    r.ddq = softgrip::Vec2::Constant(-1.6 * std::sin(2.0 * m.t));
    const softgrip::Vec2& p = c.step(1e-3, m, r);
    out.push_back(p[0]);
    out.push_back(p[1]);
    m.p = p;
  }
  return out;
}
}  // namespace

// [controller.adaptive]'s keys override the preset's gains: the rig's controller commands bit
// for bit what one built here from the normalised preset with those keys over it does.
TEST(RigConfig, AdaptiveKeysOverThePresetReachTheController) {
  std::string text = readFile(kExample);
  text = std::regex_replace(text, std::regex("\nKv = 0.002\n"),
                            "\nKv = [0.004, 0.003]\nvalve_lag_ms = [20, 40]\nleakage = 0.01\nforgetting = 0.1\n");
  const std::string path = ::testing::TempDir() + "adaptive_keys_rig.toml";
  std::ofstream(path) << text;
  const RigConfig c = loadRigConfig(path);
  const softgrip::FingerModelT<2> est = softgrip::FingerModelT<2>::thesis();
  softgrip::AdaptiveSlidingGains g = softgrip::adaptiveGainsPreset<2>("normalised", est);
  g.Kv = softgrip::Vec2(0.004, 0.003);
  g.valve_lag = softgrip::Vec2(0.02, 0.04);
  g.leakage = 0.01;
  g.forgetting = 0.1;
  g.p_max = std::min(c.loop.segment[0].p_max_bar, c.loop.segment[1].p_max_bar);
  g.rate_limit = c.loop.rate_limit_bar_per_s;
  softgrip::AdaptiveSlidingControllerT<2> direct(est, g);
  const std::vector<double> want = jointCommands(direct);
  EXPECT_EQ(jointCommands(*makeController(c, "adaptive")), want);
  EXPECT_NE(jointCommands(*makeController(loadRigConfig(kExample), "adaptive")), want);
  // and the PID's keys: [controller.pid] of the example is Table 4.2, PidGains()' defaults
  softgrip::PidGains p;
  p.p_max = g.p_max;
  p.rate_limit = g.rate_limit;
  softgrip::PidControllerT<2> pid(est.alpha, p);
  EXPECT_EQ(jointCommands(*makeController(c, "pid")), jointCommands(pid));
}

// [virtual_rig] finger = "plant.json": the one-finger plant's model from a `softgrip identify
// --out` file (relative to the rig file), in the board's plant and the offline twin alike; a
// bad file is refused naming the key, and the gripper and the hand refuse it.
TEST(RigConfig, VirtualRigFingerFromAParameterFileIsThePlant) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "other_plant.json")
      << R"({"lengths": [0.061, 0.083], "masses": [0.012, 0.027], "stiffness": [0.05, 0.09],
             "damping": [0.003, 0.004], "alpha": [0.06, 0.08], "gravity": [0.0, 9.81]})";
  const std::string text = std::regex_replace(readFile(kExample), std::regex(R"(\[virtual_rig\]([^\n]*)\n)"),
                                              "[virtual_rig]$1\nfinger = \"other_plant.json\"\n",
                                              std::regex_constants::format_first_only);
  const std::string path = dir + "other_plant_rig.toml";
  std::ofstream(path) << text;
  const RigConfig c = loadRigConfig(path);
  EXPECT_EQ(c.virtual_rig.finger, dir + "other_plant.json");
  const softgrip::FingerModelT<2> m = plantFinger(c);
  EXPECT_EQ(m.length, softgrip::Vec2(0.061, 0.083));
  EXPECT_EQ(m.stiffness, softgrip::Vec2(0.05, 0.09));
  EXPECT_EQ(m.alpha, softgrip::Vec2(0.06, 0.08));
  VirtualRigPlant plant(c);
  EXPECT_EQ(plant.rig().truth().length, softgrip::Vec2(0.061, 0.083));
  EXPECT_EQ(plant.rig().truth().damping, softgrip::Vec2(0.003, 0.004));
  EXPECT_THROW(requireThesisPlant(c, "--gripper"), ConfigError);
  EXPECT_NO_THROW(requireThesisPlant(loadRigConfig(kExample), "--gripper"));
  EXPECT_EQ(plantFinger(loadRigConfig(kExample)).length, softgrip::FingerModelT<2>::thesis().length);

  std::ofstream(dir + "short_plant.json") << R"({"lengths": [0.061], "masses": [0.012, 0.027]})";
  std::ofstream(path) << std::regex_replace(text, std::regex("other_plant"), "short_plant");
  try {
    plantFinger(loadRigConfig(path));
    ADD_FAILURE() << "a one-length parameter file was taken as the plant";
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("virtual_rig.finger: "), std::string::npos) << w;
    EXPECT_NE(w.find("short_plant.json"), std::string::npos) << w;
    EXPECT_NE(w.find("lengths"), std::string::npos) << w;
  }
  EXPECT_NE(errorWith(R"(\[virtual_rig\]([^\n]*)\n)", "[virtual_rig]$1\nfinger = 3\n").find("virtual_rig.finger"),
            std::string::npos);
}
