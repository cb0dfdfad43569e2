#include "softgrip/control/shaped_locked_controller.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "softgrip/control/input_check.hpp"

namespace softgrip {

namespace {

const char* const kSegmentTags[4] = {"f1s1", "f1s2", "f2s1", "f2s2"};

std::vector<std::string> shapedLockedSignalNames() {
  std::vector<std::string> names;
  for (const char* s : {"x_tip1", "y_tip1", "x_tip2", "y_tip2", "eL_x", "eL_y", "eE_x", "eE_y",
                        "sL_x", "sL_y", "sE_x", "sE_y", "FL_hat_x", "FL_hat_y", "FE_hat_x",
                        "FE_hat_y", "grip_force_x", "grip_force_y", "grip_force"})
    names.push_back(s);
  for (const char* t : kSegmentTags) names.push_back(std::string("length_hat_") + t);
  for (const char* sys : {"L", "E"})
    for (const char* par : {"mass", "stiffness", "damping"})
      for (const char* t : kSegmentTags) names.push_back(par + std::string("_") + sys + "_hat_" + t);
  for (const char* t : kSegmentTags) names.push_back(std::string("tau_") + t);
  names.push_back("tip_from_camera");
  for (const char* t : {"squeeze_target", "squeeze_need", "load_felt_x", "load_felt_y"}) names.push_back(t);
  for (const char* t : {"grasp_phase", "squeeze_felt", "width_ref"}) names.push_back(t);
  for (const char* t : {"slip_tripped", "slip_use", "slip_squeeze"}) names.push_back(t);
  // finger 1's only: a record carries at most 64 signals (finger 2's: stiffnessError(1))
  for (const char* t : {"f1s1", "f1s2"}) names.push_back(std::string("stiffness_error_") + t);
  return names;
}

void requireFinite(double v, bool ok, const char* what, const char* need) {
  if (!ok || !std::isfinite(v))
    throw std::invalid_argument(std::string("shaped-locked ") + what + " = " + std::to_string(v) +
                                ", expected " + need);
}

// theta of one finger in the stacked order the regressors use: [masses, K, D].
Eigen::Matrix<double, 6, 1> fingerTheta(const FingerModelT<2>& m) { return dynamicParameters(m); }

Vec<4> stackedAlpha(const FingerModelT<2>& a, const FingerModelT<2>& b) {
  Vec<4> alpha;
  alpha << a.alpha, b.alpha;
  return alpha;
}

// J^+ = J^T (J J^T + mu_eff^2 I)^-1 for a 2 x 2 J: the exact inverse while the smallest
// singular value sigma of J is above the band width, damped inside the band with
// mu_eff^2 = mu^2 (1 - (sigma/band)^2) (singularity-robust inverse, Nakamura and Hanafusa 1986;
// Chiaverini 1997). A constant damping biases J J^+ away from I everywhere: the tips then
// follow a scaled-down reference rate, and at mu = 5 mm the thesis path kept a 5-12 mm error
// with the exact model.
Mat2 dampedInverse(const Mat2& J, double mu, double band) {
  const Mat2 A = J * J.transpose();
  const double tr = A.trace(), det = A.determinant();
  const double sigma2 = 0.5 * (tr - std::sqrt(std::max(0.0, tr * tr - 4.0 * det)));
  const double b2 = band * band;
  const double mu2 = sigma2 < b2 ? mu * mu * (1.0 - sigma2 / b2) : 0.0;
  return J.transpose() * (A + mu2 * Mat2::Identity()).inverse();
}

// Per chamber (finger 1 seg 1, seg 2, finger 2 seg 1, seg 2): valve_lag, or segment 2's own.
Vec<4> chamberLags(const ShapedLockedGains& g) {
  const double t2 = g.valve_lag_segment2 < 0.0 ? g.valve_lag : g.valve_lag_segment2;
  Vec<4> lag;
  lag << g.valve_lag, t2, g.valve_lag, t2;
  return lag;
}

// K_0 q + G_0(q) + D_0 dq: the told model's torque in slow motion at (q, dq), from the
// regressor's centre-of-mass Jacobians (data after dynamicRegressor at q). The damping term is
// not small: on the chapter-7 path the segments turn at up to 2 rad/s, and D dq is then about
// half the torque a 0.45 N squeeze takes; inertia and Coriolis stay below 1/10 of it.
Vec2 quasiStaticTorque(const FingerModelT<2>& m, const FingerDataT<2>& d, const Vec2& q, const Vec2& dq) {
  Vec2 tau = m.stiffness.cwiseProduct(q) + m.damping.cwiseProduct(dq);
  for (int j = 0; j < 2; ++j) tau.noalias() -= m.mass[j] * d.J_com.block<2, 2>(2 * j, 0).transpose() * m.gravity;
  return tau;
}

}  // namespace

GripForceSettings ShapedLockedGains::gripSettings() const {
  GripForceSettings s;
  s.friction_min = friction_min;
  s.object_mass = object_mass;
  s.margin = grip_margin;
  s.aim = grip_aim;
  s.force_min = grip_force_min;
  s.force_max = grip_force_max;
  s.load_filter_time = load_filter_time;
  s.prior_fade_time = prior_fade_time;
  s.disturbance_max = disturbance_max;
  return s;
}

ShapedLockedGains shapedLockedThesisGains() {
  ShapedLockedGains g;
  g.kp_L = 200.0;
  g.kv_L = 3.0;
  g.Gamma_Lk = 0.0325;
  g.Gamma_Ld = 0.4;
  g.P_L = 1.0;
  g.lambda_1 = 20.0;
  g.k_E = 100.0;
  g.kd_E = 5.0;
  g.Gamma_Ed = 0.4;
  g.P_E = 1.0;
  g.lambda_2 = 20.0;
  g.prediction_gain = 0.0;  // eq. 6-25 alone
  return g;
}

ShapedLockedGains shapedLockedVirtualRigGains() {
  ShapedLockedGains g;
  g.kd_E = 2.0;
  g.k_E = 4.0;
  g.lambda_2 = 6.0;
  g.lambda_1 = 6.0;
  g.kv_L = 1.5;
  g.gripping_feedforward = true;
  g.valve_lag = 0.03;
  g.valve_lag_segment2 = 0.05;
  g.pressure_lead = true;
  g.pressure_loop_time = 0.001;
  // the flex reading's RC lag 1/(2 pi 30 Hz), twice: the rate estimate is read through the
  // same filter and lags by about as much again (measured at T_d = 1 ms: without it the object
  // slips 2.0-2.5 mm, with 2x 1.0-1.3 mm; docs/control.md)
  g.sensor_lag = 2.0 / (2.0 * M_PI * 30.0);
  // the lead's chatter lifts the felt friction use past the slip detector's share for a few
  // ms at a time in a steady hold: a higher share and a dwell (docs/control.md, "Slip")
  g.slip.trip_share = 0.85;
  g.slip.dwell_time = 0.005;
  return g;
}

ShapedLockedGains shapedLockedSlopeLimitedGains() {
  ShapedLockedGains g = shapedLockedVirtualRigGains();
  // A command that may move only rate_limit * dt per period adds phase lag to every loop
  // through the valves: the task loops keep their margin at a fifth of the gains, the lead's
  // loop time is 3 ms, and the flex filter's lag is not undone (its q + T_s dq is a derivative
  // of the noisy angle the slope limit cannot follow). docs/control.md, "Behind a slope limit".
  constexpr double kScale = 0.2;
  for (double* k : {&g.kp_L, &g.kv_L, &g.k_E, &g.kd_E, &g.Gamma_Ed}) *k *= kScale;
  g.pressure_loop_time = 0.003;
  g.sensor_lag = 0.0;
  g.rate_limit = 20.0;
  g.regulate_squeeze = true;
  g.grip_force_max = 0.8;
  return g;
}

namespace {
ShapedLockedGains defaultGains() { return ShapedLockedGains(); }
// The presets, named once: shapedLockedPreset and shapedLockedPresetNames read this table.
constexpr std::pair<const char*, ShapedLockedGains (*)()> kPresets[] = {
    {"default", defaultGains},
    {"thesis", shapedLockedThesisGains},
    {"virtual_rig", shapedLockedVirtualRigGains},
    {"slope_limited", shapedLockedSlopeLimitedGains},
};
}  // namespace

const std::vector<std::string>& shapedLockedPresetNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& [name, _] : kPresets) v.emplace_back(name);
    return v;
  }();
  return names;
}

std::optional<ShapedLockedGains> shapedLockedPreset(const std::string& name) {
  for (const auto& [preset, make] : kPresets)
    if (name == preset) return make();
  return std::nullopt;
}

ShapedLockedController::ShapedLockedController(const FingerModelT<2>& estimate1,
                                               const FingerModelT<2>& estimate2,
                                               const GripperFrame& frame, const ShapedLockedGains& g)
    : g_(g), frame_(frame), use_camera_(g.use_camera_tips), model_{estimate1, estimate2},
      kin_{estimate1, estimate2}, data_{FingerDataT<2>(estimate1), FingerDataT<2>(estimate2)},
      kin_data_{FingerDataT<2>(estimate1), FingerDataT<2>(estimate2)}, tips_{TipEstimatorT<2>(2), TipEstimatorT<2>(2)},
      grip_(g.gripSettings()), seq_(g.sequence), slip_(g.slip), alloc_(stackedAlpha(estimate1, estimate2), g.p_max, g.rate_limit),
      loop_(chamberLags(g), g.pressure_loop_time, g.p_max,
            g.pressure_lead ? PressureLoopMode::Lead : PressureLoopMode::Boost, g.rate_limit),
      filter_(4, g.velocity_cutoff_hz), signals_(shapedLockedSignalNames()) {
  model_[0].validate();
  model_[1].validate();
  requireFinite(g.sensor_lag, g.sensor_lag >= 0.0, "sensor_lag", "a finite value >= 0 s");
  requireFinite(frame.base_separation, frame.base_separation > 0.0, "base_separation", "> 0 m");
  for (auto [v, what] : {std::pair{g.kp_L, "kp_L"}, {g.kv_L, "kv_L"}, {g.k_E, "k_E"}, {g.kd_E, "kd_E"},
                         {g.Gamma_Lk, "Gamma_Lk"}, {g.Gamma_Ld, "Gamma_Ld"}, {g.Gamma_Ed, "Gamma_Ed"},
                         {g.gripping_stiffness, "gripping_stiffness"}, {g.prediction_gain, "prediction_gain"}})
    requireFinite(v, v >= 0.0, what, "a finite value >= 0");
  for (auto [v, what] : {std::pair{g.lambda_1, "lambda_1"}, {g.lambda_2, "lambda_2"}, {g.P_L, "P_L"},
                         {g.P_E, "P_E"}, {g.force_limit, "force_limit"},
                         {g.singularity_damping, "singularity_damping"}, {g.singularity_band, "singularity_band"}})
    requireFinite(v, v > 0.0, what, "a finite value > 0");
  if (g.sequence.enabled && !g.regulate_squeeze)
    throw std::invalid_argument("shaped-locked sequence: needs regulate_squeeze = true (the sequence loads the grip-force law's squeeze)");
  if (g.slip.enabled && !g.regulate_squeeze)
    throw std::invalid_argument("shaped-locked slip.enabled: needs regulate_squeeze = true (the detector raises the grip-force law's target)");
  if (!(g.length_min_factor > 0.0 && g.length_min_factor <= 1.0 && g.length_max_factor >= 1.0))
    throw std::invalid_argument("shaped-locked length bounds: need 0 < length_min_factor <= 1 <= length_max_factor");
  if (!(g.theta_min_factor > 0.0 && g.theta_min_factor <= 1.0 && g.theta_max_factor >= 1.0))
    throw std::invalid_argument("shaped-locked theta bounds: need 0 < theta_min_factor <= 1 <= theta_max_factor");
  L0_ << estimate1.length, estimate2.length;
  L_min_ = g.length_min_factor * L0_;
  L_max_ = g.length_max_factor * L0_;
  theta0_ << fingerTheta(estimate1), fingerTheta(estimate2);
  // Physical box: masses > 0 (a zero mass would drop gravity compensation), K, D > 0 too.
  theta_min_ = g.theta_min_factor * theta0_;
  theta_max_ = g.theta_max_factor * theta0_;
  for (int i = 0; i < 2; ++i) {
    sub_[std::size_t(i)].q = Vec<2>::Zero();
    sub_[std::size_t(i)].p = Vec<2>::Zero();
    sub_[std::size_t(i)].dq = Vec<2>::Zero();
  }
  MeasurementT<4> zero;
  zero.q = zero.p = zero.dq = Vec<4>::Zero();
  reset(zero);
}

void ShapedLockedController::reset(const MeasurementT<4>& m) {
  filter_.reset(m.q, m.has_dq ? &m.dq : nullptr);
  for (auto& t : tips_) t.reset();
  L_hat_ = L0_;
  theta_L_ = theta_E_ = theta0_;
  F_L_.setZero();
  F_E_.setZero();
  e_L_.setZero(); de_L_.setZero(); s_L_.setZero();
  e_E_.setZero(); de_E_.setZero(); s_E_.setZero();
  T_L_.setZero(); T_E_.setZero(); spring_.setZero();
  grip_.reset();
  slip_.reset();
  squeeze_ = 0.0;
  grasp_axis_ = Vec2::UnitX();
  tau_.setZero();
  for (std::size_t i = 0; i < 2; ++i) {
    x_[i] = v_[i] = F_[i] = dqr_[i] = ddqr_[i] = sq_[i] = static_[i] = felt_[i] = baseline_[i] = Vec2::Zero();
    joint_felt_[i] = touch_rest_[i] = Vec2::Zero();
    // the pads touch before the contact is declared: at most the time the reference takes
    // to run a stall gap past them, and the cue's persistence
    fit_[i].reset(g_.sequence.stall_gap / g_.sequence.close_speed + 2.0 * g_.sequence.contact_time);
    kin_[i].length = L_hat_.segment<2>(2 * Eigen::Index(i));
    computeKinematics(kin_[i], kin_data_[i], Vec2(m.q.segment<2>(2 * Eigen::Index(i))));
    x_[i] = frame_.pointToGripper(int(i), kin_data_[i].tip);
  }
  seq_.reset(m.t, (x_[0] - x_[1]).norm());
  baseline_ready_ = baseline_in_contact_ = false;
  // A slope-limited command starts from the chambers' pressures (a grasp already made is
  // held, not dropped while the command ramps up from 0); m.p is zero on a vented plant.
  loop_.clear();
  if (std::isfinite(g_.rate_limit) && m.p.allFinite()) {
    alloc_.startFrom(m.p);
    loop_.startFrom(m.p);
  } else {
    alloc_.zero();
  }
  fault_ = ControllerFault::Ok;
  signals_.clear();
}

// Finger i's tip, rate, Jacobian and its rate in the gripper frame, with L_hat; the camera tip
// (finger frame after pointToFinger) carried to now when the gains say to read it.
void ShapedLockedController::fingerKinematics(int i, const MeasurementT<4>& m, const Vec4& dq) {
  const std::size_t k = std::size_t(i);
  const Vec2 qi = q_.segment<2>(2 * i), dqi = dq.segment<2>(2 * i);
  kin_[k].length = L_hat_.segment<2>(2 * i);
  computeKinematics(kin_[k], kin_data_[k], qi);
  computeKinematicsDerivatives(kin_[k], kin_data_[k], dqi);
  Vec2 local = kin_data_[k].tip;
  if (use_camera_) {
    MeasurementT<2>& s = sub_[k];
    const TipSample& cam = m.tips[k];
    s.t = m.t;
    s.q = qi;
    s.tips[0] = cam;
    if (cam.valid) s.tips[0].x = frame_.pointToFinger(i, cam.x);
    local = tips_[k].update(s, kin_data_[k].tip, kin_[k].length);
  }
  x_[k] = frame_.pointToGripper(i, local);
  J_[k] = mirrorRows(i, kin_data_[k].J_tip);
  dJ_[k] = mirrorRows(i, kin_data_[k].dJ_tip);
  v_[k] = J_[k] * dqi;
  Jpinv_[k] = dampedInverse(J_[k], g_.singularity_damping, g_.singularity_band);
}

GripperReference ShapedLockedController::sequenced(const GripperReference& r) const {
  GripperReference out = r;
  if (!g_.sequence.enabled || !seq_.positionsWidth()) return out;
  const Vec2 dir = r.xE.norm() > 1e-9 ? Vec2(r.xE.normalized()) : grasp_axis_;
  out.xE = seq_.widthReference() * dir;
  out.dxE = seq_.widthRate() * dir;
  out.ddxE.setZero();
  return out;
}

const Vec<4>& ShapedLockedController::step(double dt, const MeasurementT<4>& m, const GripperReference& r_in) {
  fault_ = checkControllerInputs(dt, m, r_in);
  if (fault_ == ControllerFault::Ok && m.tips[1].valid && !(std::isfinite(m.tips[1].t) && m.tips[1].x.allFinite()))
    fault_ = ControllerFault::NonFiniteMeasurement;
  if (fault_ != ControllerFault::Ok) {
    tau_.setZero();
    return alloc_.zero();
  }
  // The observer: the thesis's hatted rates are J_hat times the filtered angle rates.
  if (m.has_dq) filter_.reset(m.q, &m.dq); else filter_.update(dt, m.q);
  const Vec4 dq = m.has_dq ? Vec4(m.dq) : Vec4(filter_.rate());
  // The flex amplifier's RC filter (time constant T_s) delays the angle by T_s at the
  // frequencies the grasp's tilt loop works at: q ~ q_meas + T_s dq undoes it to first order.
  q_ = m.q + g_.sensor_lag * dq;
  fingerKinematics(0, m, dq);
  fingerKinematics(1, m, dq);
  const GripperReference r = sequenced(r_in);
  // While the sequence positions the width (closing, opening) the shaped loop acts on it
  // whole; otherwise the grip-force law sets the squeeze along the grasp axis.
  const bool regulate = g_.regulate_squeeze && !(g_.sequence.enabled && seq_.positionsWidth());

  // Errors and sliding variables on the midpoint and the difference (S0, eq. 6-4).
  e_L_ = 0.5 * (x_[0] + x_[1]) - r.xL;
  e_E_ = (x_[0] - x_[1]) - r.xE;
  de_L_ = 0.5 * (v_[0] + v_[1]) - r.dxL;
  de_E_ = (v_[0] - v_[1]) - r.dxE;
  const Vec2 XE = x_[0] - x_[1];
  if (XE.norm() > 1e-9) grasp_axis_ = XE.normalized();
  // Under the grip-force law the width along the grasp axis is the object's: the shaped loop
  // acts across the axis, and along it only damps the tips' relative rate.
  const Mat2 across = regulate ? Mat2(Mat2::Identity() - grasp_axis_ * grasp_axis_.transpose())
                                          : Mat2(Mat2::Identity());
  if (regulate) {
    e_E_ = across * e_E_;
    de_E_ = across * de_E_ + grasp_axis_ * grasp_axis_.dot(v_[0] - v_[1]);
  }
  s_L_ = de_L_ + g_.lambda_1 * e_L_;
  s_E_ = de_E_ + g_.lambda_2 * e_E_;
  const Vec2 vLr = r.dxL - g_.lambda_1 * e_L_, aLr = r.ddxL - g_.lambda_1 * de_L_;
  const Vec2 vEr = across * r.dxE - g_.lambda_2 * e_E_, aEr = across * r.ddxE - g_.lambda_2 * (across * de_E_);

  // Each finger's joint reference and its tip-force regressor W_i = J_i^+T Y_d,i.
  for (int i = 0; i < 2; ++i) {
    const std::size_t k = std::size_t(i);
    const double half = i == 0 ? 0.5 : -0.5;  // S0^-1: v_1r = v_Lr + v_Er/2, v_2r = v_Lr - v_Er/2
    const Vec2 vr = vLr + half * vEr, ar = aLr + half * aEr;
    dqr_[k] = Jpinv_[k] * vr;
    ddqr_[k] = Jpinv_[k] * (ar - dJ_[k] * dqr_[k]);
    const Vec2 qi = q_.segment<2>(2 * i), dqi = dq.segment<2>(2 * i);
    sq_[k] = dqi - dqr_[k];
    const RegressorMat<2>& Y = dynamicRegressor(model_[k], data_[k], qi, dqi, dqr_[k], ddqr_[k]);
    W_[k].noalias() = Jpinv_[k].transpose() * Y;
    static_[k] = quasiStaticTorque(model_[k], data_[k], qi, dqi);
  }

  // Locked (6-24) and shaped (6-35) forces; the gripping spring (6-63) is the shaped force
  // -K_s X_E; tip forces by S0^T, joint torques by J^T.
  // eq. 6-63 as printed: a spring on the measured X_E (position feedback of gain K_s); or the
  // same squeeze at the reference X_Ed, fed forward (no feedback through the valve lag)
  spring_ = -g_.gripping_stiffness * (g_.gripping_feedforward ? r.xE : XE);
  if (g_.regulate_squeeze) spring_.setZero();  // the squeeze is regulateSqueeze's (or the sequence's width loop's)
  T_L_.noalias() = W_[0] * theta_L_.head<6>() + W_[1] * theta_L_.tail<6>();
  T_L_ -= g_.kv_L * de_L_ + g_.kp_L * e_L_ + F_L_;
  T_E_.noalias() = 0.5 * (W_[0] * theta_E_.head<6>() - W_[1] * theta_E_.tail<6>());
  T_E_ -= g_.kd_E * s_E_ + g_.k_E * e_E_ + F_E_;
  T_E_ += spring_;
  F_[0] = 0.5 * T_L_ + T_E_;
  F_[1] = 0.5 * T_L_ - T_E_;
  if (g_.regulate_squeeze) feltTipForces(m);
  if (g_.sequence.enabled) followBaseline(dt);
  tau_.head<2>().noalias() = J_[0].transpose() * F_[0];
  tau_.tail<2>().noalias() = J_[1].transpose() * F_[1];
  if (regulate) regulateSqueeze(dt, r);
  const Vec<4>& p = alloc_.allocate(tau_, dt);
  adapt(dt, dq);
  if (g_.sequence.enabled) advanceSequence(m.t, dt);
  publishSignals();
  return loop_.enabled() ? loop_.command(dt, p, m.p) : p;
}

// The tip force [N, gripper frame] finger i's torques tau make in slow motion by the told
// model: J^+T (tau - K_0 q - G_0(q) - D_0 dq).
Vec2 ShapedLockedController::staticTipForce(int i, const Vec2& tau) const {
  const std::size_t k = std::size_t(i);
  return Jpinv_[k].transpose() * (tau - static_[k]);
}

// The grip-force law: the load the tips feel (from the chamber pressures) sets the squeeze
// target; the torques are then corrected along the grasp axis so that, by the told model,
// each pad presses with the target whatever the adaptation did to the rest of the law. Only
// the internal force is set: the difference of the pads' forces along the axis (which moves
// the object along it) stays the locked law's.
void ShapedLockedController::feltTipForces(const MeasurementT<4>& m) {
  for (int i = 0; i < 2; ++i) {
    const std::size_t k = std::size_t(i);
    joint_felt_[k] = model_[k].alpha.cwiseProduct(m.p.segment<2>(2 * i)) - static_[k];
    felt_[k] = Jpinv_[k].transpose() * joint_felt_[k];
  }
}

// A finger that touches nothing, at rest or moving slowly, feels through the told model only
// the model's error: J^+T (K - K_0) q and the like, which at the open start's bend is several
// times the contact force the sequence looks for (5 % in K: ~0.2 N). Taken at the start, where
// the fingers stand open, and followed while the width is positioned, that baseline is fed
// forward (so the tips go where the told model says) and taken off what the pads feel (so a
// squeeze is the contact's). Fed forward, it also integrates whatever force the loops still
// ask for: the width loop's integral action, at rate 1 / baseline_time. In contact it keeps
// its value at the touch, plus (pose_baseline) the change of the model's error along the pose
// that the stiffness error fitted in free motion makes: the hold moves the fingers far from
// the touch's bend. Until baseline_time has passed it is the mean of every sample since the
// start (one noisy sample would be fed forward as a step), then a low-pass of that time. The
// fit takes no sample while the sequence says the tips are pushed: on the virtual rig the
// contact can be declared 0.7 s after the pads press, and fitted, that pressing read as 20 %
// of segment 1's K.
void ShapedLockedController::followBaseline(double dt) {
  baseline_age_ = baseline_ready_ ? baseline_age_ + dt : dt;
  const bool free = seq_.positionsWidth();
  const double memory = std::min(g_.sequence.baseline_time, baseline_age_);
  const double a = free && std::isfinite(memory) ? std::min(1.0, dt / memory) : 0.0;
  for (std::size_t k = 0; k < 2; ++k) {
    if (free) {
      baseline_[k] += (baseline_ready_ ? a : 1.0) * (felt_[k] - baseline_[k]);
      if (g_.sequence.pose_baseline && !seq_.pressing())
        fit_[k].add(dt, g_.sequence.baseline_time, joint_felt_[k], q_.segment<2>(2 * Eigen::Index(k)));
    } else {
      if (!baseline_in_contact_) touch_rest_[k] = baseline_[k] - poseError(k);
      baseline_[k] = touch_rest_[k] + poseError(k);
    }
    felt_[k] -= baseline_[k];
    F_[k] += baseline_[k];
  }
  baseline_in_contact_ = !free;
  baseline_ready_ = true;
}

// The tip force finger k's fitted stiffness error makes at its pose now: J^+T (K - K_0) q [N].
Vec2 ShapedLockedController::poseError(std::size_t k) const {
  const Vec2 qk = q_.segment<2>(2 * Eigen::Index(k));
  return Jpinv_[k].transpose() * fit_[k].stiffnessErrorHeldBack().cwiseProduct(qk);
}

// The sequence reads the squeeze the pressures make (half the pads' difference along the
// axis) and the width; entering the hold starts the grip law afresh, so the told mass's
// prior fades from the lift, not from the first touch (on the support the load is not felt).
void ShapedLockedController::advanceSequence(double t, double dt) {
  const Vec2& a = grasp_axis_;
  const double felt = 0.5 * (a.dot(felt_[1]) - a.dot(felt_[0]));
  const GraspPhase before = seq_.phase();
  // the width's rate by the angles: d|x_1 - x_2|/dt = a.(v_1 - v_2), a the grasp axis
  const double rate = g_.sequence.still_from_angles ? a.dot(v_[0] - v_[1]) : std::numeric_limits<double>::quiet_NaN();
  seq_.update(t, dt, (x_[0] - x_[1]).norm(), felt, grip_.target(), rate);
  if (before != GraspPhase::Hold && seq_.phase() == GraspPhase::Hold) grip_.reset();
}

void ShapedLockedController::regulateSqueeze(double dt, const GripperReference& r) {
  const Vec2& a = grasp_axis_;  // from tip 2 to tip 1: finger 1 presses along -a, finger 2 along +a
  const Vec2 felt = felt_[0] + felt_[1];
  // Friction carries the load across the axis; along it the pads' normal forces do (the
  // locked law's). Along the axis the felt sum is also where the two fingers' squeezes fail
  // to cancel (valve lags, model error): fed back, it would raise the squeeze that made it.
  const Vec2 load = felt - a * a.dot(felt);
  squeeze_ = grip_.update(dt, load, r.ddxL);
  // Slip is watched once the object hangs in the pads (the hold and the place, or a grasp
  // already made): on its support the pads carry nothing and the use means nothing.
  const bool lifted = !g_.sequence.enabled || seq_.phase() == GraspPhase::Hold || seq_.phase() == GraspPhase::Place;
  const double felt_squeeze = 0.5 * (a.dot(felt_[1]) - a.dot(felt_[0]));
  squeeze_ = slip_.update(dt, load, felt_squeeze, squeeze_, grip_.settings(), lifted);
  if (g_.sequence.enabled) {
    const GraspPhase ph = seq_.phase();
    if (ph == GraspPhase::Load) squeeze_ = std::max(seq_.contactSqueeze(), seq_.squeezeScale() * squeeze_);
    if (ph == GraspPhase::Release) squeeze_ *= seq_.squeezeScale();
  }
  // (what the torques make by the told model, less its error: the pads' squeeze)
  const Vec2 f0 = staticTipForce(0, tau_.head<2>()) - baseline_[0], f1 = staticTipForce(1, tau_.tail<2>()) - baseline_[1];
  const double made = 0.5 * (a.dot(f1) - a.dot(f0));
  const Vec2 add = (squeeze_ - made) * a;
  tau_.head<2>().noalias() -= J_[0].transpose() * add;
  tau_.tail<2>().noalias() += J_[1].transpose() * add;
  spring_ = -squeeze_ * a;
}

// Adaptation laws (6-25, 6-30, 6-31, 6-36, 6-37) with projection and anti-windup.
void ShapedLockedController::adapt(double dt, const Vec4& dq) {
  // A segment clipped in the direction its joint sliding variable asks for teaches nothing
  // (its applied torque is not the commanded one): its rows of the dynamic laws are held,
  // and the force estimates and lengths (which every segment feeds) are held while any is.
  bool any_blocked = false;
  Vec4 mask;
  for (Eigen::Index j = 0; j < 4; ++j) {
    const double s = sq_[std::size_t(j / 2)][j % 2];
    const bool blocked = alloc_.blocks(j, -s);
    mask[j] = blocked ? 0.0 : 1.0;
    any_blocked = any_blocked || blocked;
  }
  // Y_Lr^T s_L = [Y_1^T J_1^+ s_L; Y_2^T J_2^+ s_L] and Y_Er^T s_E = [Y_1^T J_1^+ s_E/2;
  // -Y_2^T J_2^+ s_E/2]: the joint-space form, so that the mask acts per segment.
  for (int i = 0; i < 2; ++i) {
    const std::size_t k = std::size_t(i);
    const RegressorMat<2>& Y = data_[k].Y;  // this step's, from step()
    const Vec2 m = mask.segment<2>(2 * i);
    const Vec2 sigL = (Jpinv_[k] * s_L_).cwiseProduct(m);
    const Vec2 sigE = ((i == 0 ? 0.5 : -0.5) * (Jpinv_[k] * s_E_)).cwiseProduct(m);
    theta_L_.segment<6>(6 * i).noalias() -= (dt * g_.Gamma_Ld) * (Y.transpose() * sigL);
    theta_E_.segment<6>(6 * i).noalias() -= (dt * g_.Gamma_Ed) * (Y.transpose() * sigE);
  }
  theta_L_ = theta_L_.cwiseMax(theta_min_).cwiseMin(theta_max_);
  theta_E_ = theta_E_.cwiseMax(theta_min_).cwiseMin(theta_max_);
  if (any_blocked) return;

  // Force estimates. With the spring on, F_E must not act along the grasp axis: there it
  // would integrate the squeeze away (e_E -> 0 along the axis is the tips at the object's
  // faces with the spring cancelled: no normal force). Pi removes that component.
  F_L_ += (dt / g_.P_L) * s_L_;
  Vec2 sE = s_E_;
  if (g_.gripping_stiffness > 0.0 || g_.regulate_squeeze) {
    sE -= grasp_axis_ * grasp_axis_.dot(sE);
    F_E_ -= grasp_axis_ * grasp_axis_.dot(F_E_);  // keep it across the axis as the axis turns
  }
  F_E_ += (dt / g_.P_E) * sE;
  F_L_ = F_L_.cwiseMax(-g_.force_limit).cwiseMin(g_.force_limit);
  F_E_ = F_E_.cwiseMax(-g_.force_limit).cwiseMin(g_.force_limit);

  // Lengths (6-25) from the camera's tips only: with the kinematics alone the errors are
  // measured through L_hat itself and carry no information about the true lengths.
  if (!use_camera_ || g_.Gamma_Lk <= 0.0 || !tips_[0].hasCamera() || !tips_[1].hasCamera()) return;
  // The adaptation must see position errors only (the rates are estimated through L_hat;
  // docs/control.md): the weights are the ones the Lyapunov function's cancellation needs.
  Mat24 YLk, YEk;
  Vec4 q4;
  q4 << sub_[0].q, sub_[1].q;
  lockedShapedVelocityRegressors(q4, dq, YLk, YEk);
  Vec4 grad = YLk.transpose() * ((g_.kp_L + g_.lambda_1 * g_.kv_L) * e_L_) +
              YEk.transpose() * (g_.k_E * e_E_);
  // The camera prediction term (composite adaptation, as the Cartesian controller's): each
  // finger's last camera tip against its kinematics at the capture angles, in its own frame
  // (the mirror is orthogonal, so the gripper frame would give the same gradient).
  if (g_.prediction_gain > 0.0)
    for (int i = 0; i < 2; ++i) {
      const TipEstimatorT<2>& t = tips_[std::size_t(i)];
      const Mat2 Yc = t.captureRegressor();
      const Vec2 eps = t.cameraTip() - Yc * L_hat_.segment<2>(2 * i);
      grad.segment<2>(2 * i).noalias() += Yc.transpose() * (g_.prediction_gain * eps);
    }
  L_hat_ += (dt * g_.Gamma_Lk) * grad;
  L_hat_ = L_hat_.cwiseMax(L_min_).cwiseMin(L_max_);
}

void ShapedLockedController::publishSignals() {
  int k = 0;
  signals_.set(k, x_[0]); k += 2;
  signals_.set(k, x_[1]); k += 2;
  signals_.set(k, e_L_); k += 2;
  signals_.set(k, e_E_); k += 2;
  signals_.set(k, s_L_); k += 2;
  signals_.set(k, s_E_); k += 2;
  signals_.set(k, F_L_); k += 2;
  signals_.set(k, F_E_); k += 2;
  signals_.set(k, spring_); k += 2;  // eq. 6-63's f_1 = K_s (x2 - x1) = -K_s X_E, on tip 1
  signals_[k++] = spring_.norm();
  signals_.set(k, L_hat_); k += 4;
  // [masses, K, D] per system, each over the four segments (finger 1 then finger 2).
  for (const Vec12* th : {&theta_L_, &theta_E_})
    for (int par = 0; par < 3; ++par)
      for (int f = 0; f < 2; ++f) {
        signals_.set(k, th->segment<2>(6 * f + 2 * par));
        k += 2;
      }
  signals_.set(k, tau_); k += 4;
  signals_[k++] = use_camera_ && tips_[0].hasCamera() && tips_[1].hasCamera() ? 1.0 : 0.0;
  signals_[k++] = g_.regulate_squeeze ? grip_.target() : 0.0;
  signals_[k++] = g_.regulate_squeeze ? grip_.need() : 0.0;
  signals_.set(k, grip_.load()); k += 2;
  signals_[k++] = g_.sequence.enabled ? double(int(seq_.phase())) : -1.0;
  signals_[k++] = seq_.feltSqueeze();
  signals_[k++] = g_.sequence.enabled && seq_.positionsWidth() ? seq_.widthReference() : 0.0;
  signals_[k++] = slip_.tripped() ? 1.0 : 0.0;
  signals_[k++] = slip_.use();
  signals_[k++] = slip_.raised();
  signals_.set(k, stiffnessError(0)); k += 2;
}

}  // namespace softgrip
