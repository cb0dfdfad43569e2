// softgrip._core.io: the C++ wire-protocol encoder/decoder and CAN mapping seen from Python,
// for tooling and for the cross-checks against the pure-Python implementation
// (softgrip.protocol) and against docs/softgrip.dbc (cantools). A message is a dict:
//   {"type": "SensorFrame", "seq": 7, "board_time_us": ..., "flex": [n], "pressure": [n],
//    "status": ...}; field names as in cpp/include/softgrip/io/messages.hpp, a message's
//   channel count is the length of its lists (1..16).
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "registry.hpp"
#include "softgrip/io/can_mapping.hpp"
#include "softgrip/io/errors.hpp"
#include "softgrip/io/frame_codec.hpp"
#include "softgrip/rt/replay_transport.hpp"
#include "softgrip/rt/rig_loop.hpp"
#include "softgrip/io/tip_datagram.hpp"

namespace softgrip::py_bind {
namespace {

namespace py = pybind11;
using namespace softgrip::io;

template <class T>
T field(const py::dict& d, const char* key) {
  if (!d.contains(key)) throw py::key_error(std::string("message field '") + key + "' missing");
  return d[key].cast<T>();
}
// A list of 1..kMaxChannels counts (one per channel the message carries).
Counts counts(const py::dict& d, const char* key, std::uint8_t& channels) {
  const auto v = field<std::vector<long>>(d, key);
  if (v.empty() || v.size() > static_cast<std::size_t>(kMaxChannels))
    throw py::value_error(std::string(key) + ": expected 1.." + std::to_string(kMaxChannels) + " counts, got " +
                          std::to_string(v.size()));
  Counts c{};
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] < 0 || v[i] > 65535) throw py::value_error(std::string(key) + ": counts must be in [0, 65535]");
    c[i] = static_cast<std::uint16_t>(v[i]);
  }
  channels = static_cast<std::uint8_t>(v.size());
  return c;
}
py::list list(const Counts& c, int channels) {
  py::list l;
  for (int i = 0; i < channels; ++i) l.append(c[i]);
  return l;
}

Message fromDict(const py::dict& d) {
  Message m;
  m.seq = field<std::uint16_t>(d, "seq");
  const std::string type = field<std::string>(d, "type");
  if (type == "Hello") {
    m.payload = Hello{field<std::uint16_t>(d, "version"), field<std::uint16_t>(d, "flags")};
  } else if (type == "HelloAck") {
    HelloAck a;
    a.version = field<std::uint16_t>(d, "version");
    a.n_flex = field<std::uint8_t>(d, "n_flex");
    a.n_pressure = field<std::uint8_t>(d, "n_pressure");
    a.n_valves = field<std::uint8_t>(d, "n_valves");
    a.sample_rate_hz = field<std::uint16_t>(d, "sample_rate_hz");
    const std::string target = field<std::string>(d, "target");
    if (!a.setTarget(target))
      throw py::value_error("HelloAck target '" + target + "': at most " + std::to_string(kMaxTarget) +
                            " printable ASCII characters, no space");
    m.payload = a;
  } else if (type == "SensorFrame") {
    SensorFrame f;
    f.board_time_us = field<std::uint32_t>(d, "board_time_us");
    std::uint8_t n_pressure = 0;
    f.flex = counts(d, "flex", f.channels);
    f.pressure = counts(d, "pressure", n_pressure);
    if (n_pressure != f.channels)
      throw py::value_error("SensorFrame: " + std::to_string(f.channels) + " flex but " + std::to_string(n_pressure) +
                            " pressure counts (one channel count for both)");
    f.status = field<std::uint16_t>(d, "status");
    m.payload = f;
  } else if (type == "ValveCommand") {
    ValveCommand v;
    v.valve = counts(d, "valve", v.channels);
    m.payload = v;
  } else if (type == "Vent") {
    m.payload = Vent{};
  } else if (type == "Heartbeat") {
    const int s = field<int>(d, "state");
    if (s < 0 || s > 3) throw py::value_error("state: expected 0..3");
    m.payload = Heartbeat{field<std::uint32_t>(d, "time_us"), static_cast<BoardState>(s),
                          field<std::uint8_t>(d, "error_count")};
  } else if (type == "Error") {
    m.payload = ErrorReport{field<std::uint16_t>(d, "code"), field<std::uint16_t>(d, "detail")};
  } else {
    throw py::value_error("unknown message type '" + type + "'");
  }
  return m;
}

py::dict toDict(const Message& m) {
  py::dict d;
  d["seq"] = m.seq;
  d["type"] = typeName(static_cast<std::uint8_t>(typeOf(m.payload)));
  if (const auto* h = std::get_if<Hello>(&m.payload)) {
    d["version"] = h->version, d["flags"] = h->flags;
  } else if (const auto* a = std::get_if<HelloAck>(&m.payload)) {
    d["version"] = a->version, d["n_flex"] = a->n_flex, d["n_pressure"] = a->n_pressure;
    d["n_valves"] = a->n_valves, d["sample_rate_hz"] = a->sample_rate_hz;
    d["target"] = std::string(a->targetName());
  } else if (const auto* f = std::get_if<SensorFrame>(&m.payload)) {
    d["board_time_us"] = f->board_time_us, d["flex"] = list(f->flex, f->channels);
    d["pressure"] = list(f->pressure, f->channels);
    d["status"] = f->status;
  } else if (const auto* v = std::get_if<ValveCommand>(&m.payload)) {
    d["valve"] = list(v->valve, v->channels);
  } else if (const auto* b = std::get_if<Heartbeat>(&m.payload)) {
    d["time_us"] = b->time_us, d["state"] = static_cast<int>(b->state), d["error_count"] = b->error_count;
  } else if (const auto* e = std::get_if<ErrorReport>(&m.payload)) {
    d["code"] = e->code, d["detail"] = e->detail;
  }
  return d;
}

// Returns the given pressures in turn, one pair per step, and records what it was handed.
class ScriptedCommands final : public ControllerT<2> {
 public:
  explicit ScriptedCommands(std::vector<std::pair<double, double>> u) : u_(std::move(u)) {
    if (u_.empty()) throw py::value_error("commands: give at least one (p1, p2) pair");
  }
  void reset(const MeasurementT<2>&) override {}
  const Vec<2>& step(double dt, const MeasurementT<2>& m, const ReferenceT<2>&) override {
    steps.emplace_back(dt, m.t);
    const auto& p = u_[k_++ % u_.size()];
    out_ << p.first, p.second;
    return out_;
  }
  ControllerFault fault() const override { return ControllerFault::Ok; }
  std::string name() const override { return "scripted"; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return 2; }
  std::vector<std::pair<double, double>> steps;

 private:
  std::vector<std::pair<double, double>> u_;
  std::size_t k_ = 0;
  Vec<2> out_ = Vec<2>::Zero();
  SignalSet signals_;
};

SegmentCalibration scriptedSegment(int ch) {
  SegmentCalibration s;
  s.flex = {ch, 2048, 0.001, -1.0, 2.0};
  s.pressure = {ch, 400, 0.0005, -0.2, 1.6};
  s.valve = {ch, 0, 1365, 4095};
  s.p_max_bar = 1.5;
  return s;
}

py::dict runScriptedLoop(const std::vector<std::tuple<double, int, py::dict>>& script,
                         const std::vector<std::pair<double, double>>& commands, double duration_s,
                         double rate_limit, double watchdog_ms, int max_out_of_sequence,
                         const std::vector<double>& lateness_ms) {
  constexpr std::int64_t kStart = 1'000'000'000;
  std::vector<rt::ScriptedMessage> s;
  for (const auto& [at_s, version, msg] : script)
    s.push_back({kStart + static_cast<std::int64_t>(std::llround(at_s * 1e9)), static_cast<std::uint8_t>(version),
                 fromDict(msg)});
  std::vector<std::int64_t> late;
  for (double l : lateness_ms) late.push_back(static_cast<std::int64_t>(std::llround(l * 1e6)));
  rt::SteppedClock clock(kStart);
  clock.setLateness(late.data(), static_cast<std::int64_t>(late.size()));
  rt::ReplayTransport link(clock, std::move(s));
  rt::RigLoopConfig cfg;
  cfg.segment[0] = scriptedSegment(0);
  cfg.segment[1] = scriptedSegment(1);
  cfg.rate_limit_bar_per_s = rate_limit;
  cfg.watchdog_s = watchdog_ms * 1e-3;
  cfg.max_out_of_sequence = max_out_of_sequence;
  cfg.handshake_timeout_s = 0.5;
  rt::LogWriter log("");
  rt::RigLoop loop(link, cfg, log, &clock);
  ScriptedCommands ctrl(commands);
  std::atomic<bool> stop{false};
  py::dict out;
  out["error"] = py::none();
  try {
    loop.run(ctrl, [](double, ReferenceT<2>& r) { r.q.setZero(), r.dq.setZero(), r.ddq.setZero(); }, duration_s, stop);
  } catch (const VersionMismatch& e) {
    out["error"] = py::make_tuple("VersionMismatch", e.what());
  } catch (const ProtocolError& e) {
    out["error"] = py::make_tuple("ProtocolError", e.what());
  } catch (const WatchdogTimeout& e) {
    out["error"] = py::make_tuple("WatchdogTimeout", e.what());
  } catch (const SensorFault& e) {
    out["error"] = py::make_tuple("SensorFault", e.what());
  } catch (const rt::ReferenceFault& e) {
    out["error"] = py::make_tuple("ReferenceFault", e.what());
  }
  py::list sent;
  for (const rt::SentMessage& m : link.sent()) sent.append(py::make_tuple((m.at_ns - kStart) * 1e-9, toDict(m.message)));
  out["sent"] = sent;
  out["steps"] = ctrl.steps;
  const rt::RunSummary& r = loop.summary();
  out["fault"] = rt::faultName(r.fault);
  out["frames_ok"] = r.frames_ok;
  out["frames_lost"] = r.frames_lost;
  out["out_of_sequence"] = r.admission.outOfSequence();
  out["controller_dt_refused"] = r.controller_dt_refused;
  out["counts_per_bar"] = cfg.segment[0].valve.counts_per_bar;
  out["p_max"] = cfg.segment[0].p_max_bar;
  return out;
}

// Tip stream datagrams (docs/protocol.md, "Tip stream") as dicts with the fields of TipSample.
io::TipSample tipFromDict(const py::dict& d) {
  io::TipSample s;
  const int finger = field<int>(d, "finger"), status = field<int>(d, "status");
  if (finger < 0 || finger >= kTipFingers) throw py::value_error("finger: expected 0.." + std::to_string(kTipFingers - 1) + ", got " + std::to_string(finger));
  if (status < 0 || status > 2) throw py::value_error("status: expected 0..2, got " + std::to_string(status));
  s.finger = static_cast<std::uint8_t>(finger);
  s.status = static_cast<TipStatus>(status);
  s.seq = field<std::uint32_t>(d, "seq");
  s.capture_time_us = field<std::uint64_t>(d, "capture_time_us");
  s.latency_us = field<std::uint32_t>(d, "latency_us");
  s.x = static_cast<float>(field<double>(d, "x"));
  s.y = static_cast<float>(field<double>(d, "y"));
  s.quality_um = field<std::uint16_t>(d, "quality_um");
  return s;
}
py::dict tipToDict(const io::TipSample& s) {
  py::dict d;
  d["finger"] = static_cast<int>(s.finger), d["status"] = static_cast<int>(s.status), d["seq"] = s.seq;
  d["capture_time_us"] = s.capture_time_us, d["latency_us"] = s.latency_us;
  d["x"] = static_cast<double>(s.x), d["y"] = static_cast<double>(s.y), d["quality_um"] = s.quality_um;
  return d;
}

auto decodeStream(const py::bytes& data) {  // auto: the typed tuple make_tuple returns names its items in the signature
  const std::string s = data;
  FrameDecoder dec;
  py::list out;
  Message msg;
  for (unsigned char c : s)
    if (dec.feed(c, msg) == FrameDecoder::Result::Message) out.append(toDict(msg));
  const DecoderStats& st = dec.stats();
  py::dict stats;
  stats["frames_ok"] = st.frames_ok;
  stats["frames_rejected"] = st.frames_rejected;
  stats["version_mismatches"] = st.version_mismatches;
  for (int r = 1; r < static_cast<int>(Reject::Count); ++r) stats[rejectName(static_cast<Reject>(r))] = st.by_reason[r];
  return py::make_tuple(out, stats);
}

void bindFrameCodec(py::module_& m) {
  m.attr("PROTOCOL_VERSION") = static_cast<int>(kProtocolVersion);
  m.attr("MAX_CHANNELS") = kMaxChannels;
  m.def(
      "encode_frame",
      [](const py::dict& msg, int version) {
        std::uint8_t buf[kMaxFrame];
        const std::size_t n = encodeFrame(fromDict(msg), buf, static_cast<std::uint8_t>(version));
        if (n == 0) throw py::value_error("not encodable: a message carries 1.." + std::to_string(kMaxChannels) + " channels");
        return py::bytes(reinterpret_cast<const char*>(buf), n);
      },
      py::arg("message"), py::arg("version") = static_cast<int>(kProtocolVersion),
      "One message as a serial frame: COBS(packet) + 0x00.");
  m.def("decode_stream", &decodeStream, py::arg("data"), "Feeds bytes to a fresh stream decoder: (messages, stats).");
}

// The CAN message table as dicts (scripts/gen_dbc.py writes the DBC from it).
py::list canTableList() {
  py::list out;
  for (const CanMessageSpec& c : canTable()) {
    py::list signals;
    for (const CanSignal& s : c.signals) {
      py::dict d;
      d["name"] = s.name, d["start"] = s.start, d["bits"] = s.bits, d["unit"] = s.unit;
      d["comment"] = s.comment, d["choices"] = s.choices;
      signals.append(d);
    }
    py::dict d;
    d["id"] = c.id, d["name"] = c.name, d["dlc"] = c.dlc, d["sender"] = c.from_host ? "HOST" : "BOARD";
    d["signals"] = signals, d["comment"] = c.comment;
    out.append(d);
  }
  return out;
}

void bindCan(py::module_& m) {
  m.def(
      "can_encode",
      [](const py::dict& msg) {
        CanFrame f[kMaxCanFrames];
        const int n = toCanFrames(fromDict(msg), f);
        if (n == 0) throw py::value_error("not representable on CAN: counts above 4095 or a channel count outside 1..16");
        py::list out;
        for (int i = 0; i < n; ++i)
          out.append(py::make_tuple(f[i].id, py::bytes(reinterpret_cast<const char*>(f[i].data), f[i].dlc)));
        return out;
      },
      py::arg("message"), "The CAN frames [(id, data)] of one message (docs/softgrip.dbc).");
  m.def(
      "can_decode",
      [](const std::vector<std::pair<std::uint32_t, py::bytes>>& frames) {
        CanAssembler a;
        py::list out;
        Message msg;
        for (const auto& [id, data] : frames) {
          const std::string s = data;
          if (s.size() > 8) throw py::value_error("CAN data longer than 8 bytes");
          CanFrame f;
          f.id = id;
          f.dlc = static_cast<std::uint8_t>(s.size());
          std::copy(s.begin(), s.end(), f.data);
          if (a.feed(f, msg) == CanAssembler::Result::Message) out.append(toDict(msg));
        }
        return out;
      },
      py::arg("frames"), "Joins CAN frames [(id, data)] into messages.");
  m.def(
      "can_table", &canTableList,
      "The CAN message table the C++ codec packs frames from (can_table.hpp), in id order:\n"
      "[{'id', 'name', 'dlc', 'sender', 'comment', 'signals': [{'name', 'start', 'bits', 'unit',\n"
      "'comment', 'choices'}]}]. scripts/gen_dbc.py writes docs/softgrip.dbc from it.");
}

void bindScriptedLoop(py::module_& m) {
  m.def("run_scripted_loop", &runScriptedLoop, py::arg("script"), py::arg("commands"), py::arg("duration"),
        py::arg("rate_limit_bar_per_s") = 20.0, py::arg("watchdog_ms") = 20.0, py::arg("max_out_of_sequence") = 10,
        py::arg("lateness_ms") = std::vector<double>{},
        "Runs the real RigLoop against a scripted board on a stepped host clock (faster than real\n"
        "time). script: [(t_s, version, message dict)] sorted by t_s (time 0 = the clock's start;\n"
        "include the HelloAck); commands: (p1, p2) bar returned by the controller in turn;\n"
        "lateness_ms: how late each host wake-up is (a stall). Calibration: flex (counts - 2048) *\n"
        "1 mrad, pressure (counts - 400) * 0.5 mbar, valve 1365 counts/bar, p_max 1.5 bar.\n"
        "Returns {'sent': [(t_s, message)], 'steps': [(dt, t)], 'error': None | (type, what),\n"
        "'fault', 'frames_ok', 'frames_lost', 'out_of_sequence', 'controller_dt_refused', ...}.");
}

void bindTipStream(py::module_& m) {
  m.attr("TIP_STREAM_VERSION") = static_cast<int>(kTipStreamVersion);
  m.def(
      "encode_tip_datagram",
      [](const py::dict& sample, int version) {
        std::uint8_t buf[kTipDatagramSize];
        if (encodeTipDatagram(tipFromDict(sample), buf, static_cast<std::uint8_t>(version)) == 0)
          throw py::value_error("tip not sendable: a valid tip needs finite x, y");
        return py::bytes(reinterpret_cast<const char*>(buf), kTipDatagramSize);
      },
      py::arg("sample"), py::arg("version") = static_cast<int>(kTipStreamVersion),
      "One tip as its 36-byte datagram.");
  m.def(
      "decode_tip_datagram",
      [](const py::bytes& data) -> py::object {
        const std::string s = data;
        io::TipSample out;
        int version = -1;
        const TipReject r = decodeTipDatagram(reinterpret_cast<const std::uint8_t*>(s.data()), s.size(), out, version);
        if (r != TipReject::None) return py::str(tipRejectName(r));
        return tipToDict(out);
      },
      py::arg("data"), "A datagram -> sample dict, or the reject reason as a str.");
}

void bindIo(py::module_& root) {
  py::module_ m = root.def_submodule("io", "Rig wire protocol (docs/protocol.md): C++ encoder/decoder");
  bindFrameCodec(m);
  bindCan(m);
  bindScriptedLoop(m);
  bindTipStream(m);
}

const RegisterBinder reg(30, &bindIo);

}  // namespace
}  // namespace softgrip::py_bind
