#include "softgrip/plant/hand_rig.hpp"

#include <sstream>
#include <string>

namespace softgrip {
namespace {

std::string fingerKey(int i) { return "finger" + std::to_string(i + 1); }

// "VirtualRigConfig: flex_noise ..." -> "HandRigConfig: finger2.flex_noise ...".
[[noreturn]] void rethrowForFinger(int i, const InvalidRigConfig& e) {
  std::string what = e.what();
  const std::string prefix = "VirtualRigConfig: ";
  if (what.compare(0, prefix.size(), prefix) == 0) what.erase(0, prefix.size());
  throw InvalidRigConfig("HandRigConfig: " + fingerKey(i) + "." + what);
}

}  // namespace

HandRigConfig HandRigConfig::resolved(int fingers) const {
  HandRigConfig c = *this;
  if (!(sample_rate > 0.0)) throw InvalidRigConfig("HandRigConfig: sample_rate must be > 0 [Hz]");
  if (c.finger.empty()) {
    for (int i = 0; i < fingers; ++i) {
      VirtualRigConfig f;
      f.sample_rate = sample_rate;
      f.seed = std::uint64_t(i + 1);
      c.finger.push_back(f);
    }
  }
  if (int(c.finger.size()) != fingers)
    throw InvalidRigConfig("HandRigConfig: finger: " + std::to_string(c.finger.size()) + " configs for a hand of " +
                           std::to_string(fingers) + " fingers");
  for (int i = 0; i < fingers; ++i) {
    try {
      c.finger[std::size_t(i)].validate();
    } catch (const InvalidRigConfig& e) {
      rethrowForFinger(i, e);
    }
    if (c.finger[std::size_t(i)].sample_rate != sample_rate) {
      std::ostringstream os;
      os << "HandRigConfig: " << fingerKey(i) << ".sample_rate = " << c.finger[std::size_t(i)].sample_rate
         << " Hz must equal the hand's sample_rate = " << sample_rate << " Hz (the hand samples every finger at once)";
      throw InvalidRigConfig(os.str());
    }
  }
  return c;
}

template <int N>
HandRigT<N>::HandRigT(const HandModelT<N>& truth, const HandRigConfig& cfg)
    : truth_(truth), cfg_(cfg.resolved(truth.fingers())) {
  const int K = fingers(), n = truth_.segments();
  rigs_.reserve(std::size_t(K));
  for (int i = 0; i < K; ++i) rigs_.emplace_back(truth_.finger(i), cfg_.finger[std::size_t(i)]);
  slice_.assign(std::size_t(K), Vec<N>::Zero(n));
  meas_.q = meas_.p = meas_.dq = Vec<Dynamic>::Zero(K * n);
  q_ = dq_ = p_ = cmd_ = Vec<Dynamic>::Zero(K * n);
  tips_ = tip_forces_ = Vec<Dynamic>::Zero(2 * K);
  reset(Vec<Dynamic>::Zero(K * n));
}

template <int N>
void HandRigT<N>::checkSize(const Vec<Dynamic>& v, const char* what) const {
  if (v.size() != truth_.n())
    throw std::invalid_argument(std::string("HandRig: ") + what + " must have " + std::to_string(truth_.n()) +
                                " entries (" + std::to_string(fingers()) + " fingers x " +
                                std::to_string(truth_.segments()) + " segments), got " + std::to_string(v.size()));
}

template <int N>
void HandRigT<N>::reset(const Vec<Dynamic>& q0) {
  checkSize(q0, "q0");
  const int n = truth_.segments();
  for (int i = 0; i < fingers(); ++i) {
    Vec<N> qi = q0.segment(i * n, n);
    rigs_[std::size_t(i)].reset(qi);
  }
  gather();
}

template <int N>
void HandRigT<N>::reset(const Vec<Dynamic>& q0, const Vec<Dynamic>& p0) {
  checkSize(q0, "q0");
  checkSize(p0, "p0");
  const int n = truth_.segments();
  for (int i = 0; i < fingers(); ++i) {
    Vec<N> qi = q0.segment(i * n, n), pi = p0.segment(i * n, n);
    rigs_[std::size_t(i)].reset(qi, pi);
  }
  gather();
}

template <int N>
void HandRigT<N>::setCommand(const Vec<Dynamic>& p) {
  checkSize(p, "command");
  const int n = truth_.segments();
  for (int i = 0; i < fingers(); ++i) {
    Vec<N>& s = slice_[std::size_t(i)];
    s = p.segment(i * n, n);
    rigs_[std::size_t(i)].setCommand(s);
    cmd_.segment(i * n, n) = rigs_[std::size_t(i)].command();  // (the state moves only in advance())
  }
}

template <int N>
void HandRigT<N>::advance() {
  for (auto& r : rigs_) r.advance();
  gather();
}

template <int N>
void HandRigT<N>::gather() {
  const int n = truth_.segments();
  const HandFrame& frame = truth_.frame();
  for (int i = 0; i < fingers(); ++i) {
    const VirtualRigT<N>& r = rigs_[std::size_t(i)];
    meas_.q.segment(i * n, n) = r.measurement().q;
    meas_.p.segment(i * n, n) = r.measurement().p;
    q_.segment(i * n, n) = r.q();
    dq_.segment(i * n, n) = r.dq();
    p_.segment(i * n, n) = r.chamberPressure();
    cmd_.segment(i * n, n) = r.command();
    tips_.segment<2>(2 * i) = frame.pointToHand(i, r.tip());
    tip_forces_.segment<2>(2 * i) = frame.vectorToHand(i, r.tipForce());
    TipSample cam = r.measurement().tips[0];
    if (cfg_.finger[std::size_t(i)].camera.enabled) cam.x = frame.pointToHand(i, cam.x);  // NaN stays NaN
    meas_.tips[std::size_t(i)] = cam;
  }
  meas_.t = rigs_[0].measurement().t;
  meas_.has_dq = false;
}

template <int N>
unsigned HandRigT<N>::provides() const {
  bool cameras = true;
  for (const VirtualRigConfig& f : cfg_.finger) cameras = cameras && f.camera.enabled;
  return kSignalAngles | kSignalPressures | (cameras ? unsigned(kSignalTip) : 0u);
}

template class HandRigT<2>;
template class HandRigT<Dynamic>;

}  // namespace softgrip
