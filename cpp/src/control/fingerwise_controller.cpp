#include "softgrip/control/fingerwise_controller.hpp"

#include <stdexcept>

namespace softgrip {

template <int N>
FingerwiseControllerT<N>::FingerwiseControllerT(std::vector<std::unique_ptr<ControllerT<N>>> controllers)
    : fingers_(std::move(controllers)) {
  if (fingers_.empty()) throw std::invalid_argument("fingerwise controller: no finger controllers");
  std::vector<std::string> names;
  for (std::size_t i = 0; i < fingers_.size(); ++i) {
    if (!fingers_[i]) throw std::invalid_argument("fingerwise controller: finger " + std::to_string(i + 1) + " has no controller");
    const ControllerT<N>& c = *fingers_[i];
    if (i == 0) segments_ = c.n();
    if (c.n() != segments_)
      throw std::invalid_argument("fingerwise controller: finger " + std::to_string(i + 1) + "'s controller has " +
                                  std::to_string(c.n()) + " segments, finger 1's " + std::to_string(segments_));
    reads_ |= c.reads();
    if (name_.find(c.name()) == std::string::npos) name_ += (name_.empty() ? "" : "+") + c.name();
    for (const std::string& s : c.signals().names()) names.push_back("f" + std::to_string(i + 1) + "_" + s);
    meas_.emplace_back();
    meas_.back().q = meas_.back().p = meas_.back().dq = Vec<N>::Zero(segments_);
    ref_.push_back({Vec<N>::Zero(segments_), Vec<N>::Zero(segments_), Vec<N>::Zero(segments_)});
  }
  u_ = Vec<Dynamic>::Zero(n());
  signals_ = SignalSet(std::move(names));
}

template <int N>
void FingerwiseControllerT<N>::slice(int i, const MeasurementT<Dynamic>& m) {
  MeasurementT<N>& s = meas_[std::size_t(i)];
  const int n = segments_;
  s.t = m.t;
  s.q = m.q.segment(i * n, n);
  s.p = m.p.segment(i * n, n);
  s.has_p = m.has_p;
  s.has_dq = m.has_dq;
  if (m.has_dq) s.dq = m.dq.segment(i * n, n);
}

template <int N>
void FingerwiseControllerT<N>::reset(const MeasurementT<Dynamic>& m) {
  if (m.q.size() != n() || m.p.size() != n())
    throw std::invalid_argument("fingerwise controller: the measurement has " + std::to_string(m.q.size()) +
                                " angles, the hand " + std::to_string(n()));
  for (int i = 0; i < fingers(); ++i) {
    slice(i, m);
    fingers_[std::size_t(i)]->reset(meas_[std::size_t(i)]);
  }
  u_.setZero();
  signals_.clear();
  fault_ = ControllerFault::Ok;
}

template <int N>
const Vec<Dynamic>& FingerwiseControllerT<N>::step(double dt, const MeasurementT<Dynamic>& m,
                                                   const ReferenceT<Dynamic>& r) {
  const int n = segments_;
  fault_ = ControllerFault::Ok;
  int first_signal = 0;
  for (int i = 0; i < fingers(); ++i) {
    slice(i, m);
    ReferenceT<N>& ri = ref_[std::size_t(i)];
    ri.q = r.q.segment(i * n, n);
    ri.dq = r.dq.segment(i * n, n);
    ri.ddq = r.ddq.segment(i * n, n);
    ControllerT<N>& c = *fingers_[std::size_t(i)];
    u_.segment(i * n, n) = c.step(dt, meas_[std::size_t(i)], ri);
    if (fault_ == ControllerFault::Ok) fault_ = c.fault();
    signals_.set(first_signal, c.signals().values());
    first_signal += c.signals().size();
  }
  if (fault_ != ControllerFault::Ok) u_.setZero();
  return u_;
}

template class FingerwiseControllerT<2>;
template class FingerwiseControllerT<Dynamic>;

}  // namespace softgrip
