#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "algo/control/normal_force_loop.hpp"
#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"

namespace wiper {

/// The controller's three behaviours (the paper's [1] and §III).
enum class ImpedanceMode : std::uint8_t {
  teach,    ///< translational stiffness 0, orientation stiff: the arm follows the hand
  execute,  ///< stiff in the table plane, compliant along the normal with a constant force
  hold,     ///< stiff everywhere at the pose where HOLD began
};

/// One mode's gains, in the table frame: axes u, v (the plane) and n (the normal, away from the
/// table); rotation isotropic.
template <typename Scalar>
struct ImpedanceGains {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  Vector3 stiffness_n_m = Vector3::Zero();  ///< along u, v, n
  Scalar rotational_stiffness_nm_rad = Scalar(0);
  /// Damping added on top of the design (N·s/m along u, v, n; N·m·s/rad): the design gives none
  /// where the stiffness is zero, so a compliant axis must have a floor (notes §1.3).
  Vector3 damping_floor_n_s_m = Vector3::Zero();
  Scalar rotational_damping_floor_nm_s_rad = Scalar(0);
  Scalar normal_force_n = Scalar(0);  ///< pressed into the table, along −n

  /// One first-order filter step toward `target` (fraction `alpha` of the way).
  void approach(const ImpedanceGains& target, Scalar alpha) {
    stiffness_n_m += alpha * (target.stiffness_n_m - stiffness_n_m);
    rotational_stiffness_nm_rad +=
        alpha * (target.rotational_stiffness_nm_rad - rotational_stiffness_nm_rad);
    damping_floor_n_s_m += alpha * (target.damping_floor_n_s_m - damping_floor_n_s_m);
    rotational_damping_floor_nm_s_rad +=
        alpha * (target.rotational_damping_floor_nm_s_rad - rotational_damping_floor_nm_s_rad);
    normal_force_n += alpha * (target.normal_force_n - normal_force_n);
  }

  /// non_finite_input for NaN/Inf; out_of_range for a negative value or a zero-stiffness axis
  /// without a damping floor (it would be undamped).
  Status validate() const {
    if (!stiffness_n_m.allFinite() || !is_finite(rotational_stiffness_nm_rad) ||
        !damping_floor_n_s_m.allFinite() || !is_finite(rotational_damping_floor_nm_s_rad) ||
        !is_finite(normal_force_n)) {
      return Status::non_finite_input;
    }
    if (stiffness_n_m.minCoeff() < Scalar(0) || rotational_stiffness_nm_rad < Scalar(0) ||
        damping_floor_n_s_m.minCoeff() < Scalar(0) ||
        rotational_damping_floor_nm_s_rad < Scalar(0) || normal_force_n < Scalar(0)) {
      return Status::out_of_range;
    }
    for (int i = 0; i < 3; ++i) {
      if (stiffness_n_m(i) == Scalar(0) && damping_floor_n_s_m(i) == Scalar(0)) {
        return Status::out_of_range;
      }
    }
    if (rotational_stiffness_nm_rad == Scalar(0) &&
        rotational_damping_floor_nm_s_rad == Scalar(0)) {
      return Status::out_of_range;
    }
    return Status::ok;
  }
};

/// Everything the Cartesian impedance controller is tuned by. The defaults are for the LWR4
/// wiping a table with a sponge: in-plane 2 000 N/m (KUKA allows 0-5 000), 150 N·m/rad
/// (0-300), ξ = 0.7 (KUKA's "good" value), a 10 N normal force.
template <typename Scalar>
struct ImpedanceParameters {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  ImpedanceGains<Scalar> teach{Vector3::Zero(), Scalar(150), Vector3::Constant(Scalar(30)),
                               Scalar(0), Scalar(0)};
  ImpedanceGains<Scalar> execute{Vector3(Scalar(2000), Scalar(2000), Scalar(0)), Scalar(150),
                                 Vector3(Scalar(0), Scalar(0), Scalar(80)), Scalar(0), Scalar(10)};
  ImpedanceGains<Scalar> hold{Vector3::Constant(Scalar(2000)), Scalar(150), Vector3::Zero(),
                              Scalar(0), Scalar(0)};
  Scalar damping_ratio = Scalar(0.7);
  /// Fraction of a gain change taken per cycle: 0.005 is franka_ros's filter, ≈ 200 ms at 1 kHz.
  Scalar gain_filter = Scalar(0.005);
  Scalar tool_length_m = Scalar(0.05);  ///< controlled point on the flange's z axis
  Scalar position_error_max_m = Scalar(0.05);
  Scalar orientation_error_max = Scalar(0.3);  ///< of 2·|vec(q_e)|, ≈ rad
  Scalar torque_step_max_nm = Scalar(1);       ///< per cycle
  Scalar nullspace_stiffness_nm_rad = Scalar(10);
  Scalar nullspace_damping_nm_s_rad = Scalar(2);
  Scalar nullspace_torque_max_nm = Scalar(5);    ///< CRISP's default cap
  Scalar pseudo_inverse_damping = Scalar(0.05);  ///< λ of Λ = (J·M⁻¹·Jᵀ + λ²I)⁻¹
  Scalar joint_limit_zone_rad = Scalar(0.15);
  Scalar joint_limit_torque_max_nm = Scalar(10);  ///< at the limit, falling linearly to 0
  /// Normal guard (EXECUTE): the pressing force fades from full at `soft` to none at `guard`
  /// approach speed, so with contact lost the tool cannot reach the guard speed; beyond `depth`
  /// under the table plane a spring pulls it back.
  Scalar normal_speed_soft_m_s = Scalar(0.04);
  Scalar normal_speed_guard_m_s = Scalar(0.1);
  Scalar normal_depth_max_m = Scalar(0.02);
  Scalar normal_depth_stiffness_n_m = Scalar(1000);
  /// The landing (EXECUTE): over the last `landing_height_m` above the table's plane the
  /// guard's speeds fall linearly to `landing_speed_fraction` of theirs, so the tool touches
  /// down at about 0.03 m/s, not 0.06 (a vertical surface's landing peaked at 22 N, its arm's
  /// ≈ 2 kg along n on the 20 kN/m sponge); a plane higher than configured is met at the
  /// approach speed, as before. In contact (the force loop's test, NormalForceLoopGains::
  /// contact_fraction) the normal damping rises by `contact_damping_n_s_m` over the floor's,
  /// which takes the bounce out of the landing; in the air it does not slow the approach.
  /// docs/arm-control.md, "Inclined and vertical surfaces".
  Scalar landing_height_m = Scalar(0.01);
  Scalar landing_speed_fraction = Scalar(0.4);
  Scalar contact_damping_n_s_m = Scalar(120);
  /// The outer loop on the contact force estimated from the joint torques (EXECUTE), and the
  /// estimate's filter (ContactForceObserver): 5 ms, well below the contact's ≈ 13 Hz. Chosen
  /// on the simulated LWR4 (docs/arm-control.md, "The contact force"): k_P 1 → 3 takes the
  /// RMS error from 0.24 to 0.20 N, k_I keeps the mean.
  NormalForceLoopGains<Scalar> force_loop{Scalar(2), Scalar(30), Scalar(0.5), Scalar(0.2)};
  Scalar force_observer_time_constant_s = Scalar(0.005);
  Scalar control_period_s = Scalar(0.001);  ///< one step() (the board's tick)
  /// A wipe's end: HOLD this far off the table along its normal, so the tool rests in the air
  /// and the next wipe (a re-wipe) presses from the approach, as the first did, not from a
  /// tool left lying on the table while the force ramps up.
  Scalar lift_at_end_m = Scalar(0.02);

  /// non_finite_input for NaN/Inf; out_of_range for a value outside its meaning (a filter not
  /// in (0, 1], a negative gain, soft >= guard speed, ...).
  Status validate() const {
    WIPER_TRY(teach.validate());
    WIPER_TRY(execute.validate());
    WIPER_TRY(hold.validate());
    WIPER_TRY(force_loop.validate());
    const Scalar values[] = {damping_ratio,
                             gain_filter,
                             tool_length_m,
                             position_error_max_m,
                             orientation_error_max,
                             torque_step_max_nm,
                             nullspace_stiffness_nm_rad,
                             nullspace_damping_nm_s_rad,
                             nullspace_torque_max_nm,
                             pseudo_inverse_damping,
                             joint_limit_zone_rad,
                             joint_limit_torque_max_nm,
                             normal_speed_soft_m_s,
                             normal_speed_guard_m_s,
                             normal_depth_max_m,
                             normal_depth_stiffness_n_m,
                             landing_height_m,
                             landing_speed_fraction,
                             contact_damping_n_s_m,
                             force_observer_time_constant_s,
                             control_period_s,
                             lift_at_end_m};
    for (const Scalar v : values) {
      if (!is_finite(v)) {
        return Status::non_finite_input;
      }
      if (v < Scalar(0)) {
        return Status::out_of_range;
      }
    }
    if (!(gain_filter > Scalar(0) && gain_filter <= Scalar(1)) ||
        !(position_error_max_m > Scalar(0)) || !(orientation_error_max > Scalar(0)) ||
        !(torque_step_max_nm > Scalar(0)) || !(pseudo_inverse_damping > Scalar(0)) ||
        !(normal_speed_soft_m_s < normal_speed_guard_m_s) || !(control_period_s > Scalar(0)) ||
        !(force_observer_time_constant_s >= control_period_s) ||
        !(lift_at_end_m <= position_error_max_m) || !(landing_height_m > Scalar(0)) ||
        !(landing_speed_fraction > Scalar(0) && landing_speed_fraction <= Scalar(1))) {
      return Status::out_of_range;
    }
    return Status::ok;
  }

  const ImpedanceGains<Scalar>& gains(ImpedanceMode mode) const {
    return mode == ImpedanceMode::teach ? teach : mode == ImpedanceMode::execute ? execute : hold;
  }
};

}  // namespace wiper
