// What the closed-loop simulator needs of a plant ("Rig"), checked at compile time (C++17:
// the detection idiom; the static_assert in simulateClosedLoop names the members). The
// virtual rig (plant layer) and the ideal rig are the two models of it.
//
//   reset(q0)            rest at bending angles q0 [rad], t = 0
//   setCommand(p)        valve command [bar], held until the next call
//   advance()            one sample period
//   measurement()        the latest MeasurementT<N> (what a controller sees)
//   provides()           the SignalMask bits that measurement carries
//   time(), q(), dq(), chamberPressure(), tip(), tipForce()   the truth, for the log
//   truth()              the FingerModelT<N> of the plant
//   config().sample_rate the controller's rate [Hz]
#pragma once

#include <type_traits>
#include <utility>

#include "softgrip/core/controller_types.hpp"

namespace softgrip {

template <class Rig, int N, class = void>
struct IsClosedLoopRig : std::false_type {};

template <class Rig, int N>
struct IsClosedLoopRig<
    Rig, N,
    std::void_t<decltype(std::declval<Rig&>().reset(std::declval<const Vec<N>&>())),
                decltype(std::declval<Rig&>().setCommand(std::declval<const Vec<N>&>())),
                decltype(std::declval<Rig&>().advance()),
                decltype(std::declval<const Rig&>().time()),
                decltype(std::declval<const Rig&>().q()), decltype(std::declval<const Rig&>().dq()),
                decltype(std::declval<const Rig&>().chamberPressure()),
                decltype(std::declval<const Rig&>().tip()),
                decltype(std::declval<const Rig&>().tipForce()),
                decltype(std::declval<const Rig&>().truth().n()),
                decltype(std::declval<const Rig&>().config().sample_rate),
                decltype(std::declval<const Rig&>().measurement()),
                decltype(std::declval<const Rig&>().provides())>>
    : std::bool_constant<
          std::is_convertible_v<decltype(std::declval<const Rig&>().measurement()), const MeasurementT<N>&> &&
          std::is_convertible_v<decltype(std::declval<const Rig&>().provides()), unsigned>> {};

}  // namespace softgrip
