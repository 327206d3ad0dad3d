#pragma once

#include "kinematic_chain.hpp"

namespace wiper {

/// The three arms the controller knows, with their sources (../shared/reference/
/// control-kinematics-bus.md §2.1; limits as published, datasheet values marked there).
namespace arm_models {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

/// KUKA LWR4(+), standard DH (d1 = 0.3105 from the kuka-lwr URDF, flange 0.078), the default:
/// the closest public relative of the paper's LWR-II. Limits ±170/±120° (URDF), 110/110/128/
/// 128/204/184/184 °/s, 176/176/100/100/100/38/38 N·m (URDF efforts).
template <typename Scalar>
ArmModel<Scalar, 7> kuka_lwr4() {
  auto s = [](double v) { return static_cast<Scalar>(v); };
  return {"kuka_lwr4",
          DhConvention::standard,
          {{{s(0), s(kPi / 2), s(0.3105), s(0)},
            {s(0), s(-kPi / 2), s(0), s(0)},
            {s(0), s(-kPi / 2), s(0.40), s(0)},
            {s(0), s(kPi / 2), s(0), s(0)},
            {s(0), s(kPi / 2), s(0.39), s(0)},
            {s(0), s(-kPi / 2), s(0), s(0)},
            {s(0), s(0), s(0), s(0)}}},
          s(0.078),
          {s(-170 * kDeg), s(-120 * kDeg), s(-170 * kDeg), s(-120 * kDeg), s(-170 * kDeg),
           s(-120 * kDeg), s(-170 * kDeg)},
          {s(170 * kDeg), s(120 * kDeg), s(170 * kDeg), s(120 * kDeg), s(170 * kDeg), s(120 * kDeg),
           s(170 * kDeg)},
          {s(110 * kDeg), s(110 * kDeg), s(128 * kDeg), s(128 * kDeg), s(204 * kDeg), s(184 * kDeg),
           s(184 * kDeg)},
          {s(176), s(176), s(100), s(100), s(100), s(38), s(38)}};
}

/// KUKA LBR iiwa 7 R800, standard DH from the lbr_fri_ros2 URDF (flange includes the 0.035 ee
/// joint). Limits ±170/±120/±175° (joint_limits.yaml), 98/98/100/130/140/180/180 °/s;
/// torques 176/176/110/110/110/40/40 N·m (KUKA datasheet, unverified in the notes).
template <typename Scalar>
ArmModel<Scalar, 7> kuka_iiwa7() {
  auto s = [](double v) { return static_cast<Scalar>(v); };
  return {"kuka_iiwa7",
          DhConvention::standard,
          {{{s(0), s(-kPi / 2), s(0.34), s(0)},
            {s(0), s(kPi / 2), s(0), s(0)},
            {s(0), s(kPi / 2), s(0.40), s(0)},
            {s(0), s(-kPi / 2), s(0), s(0)},
            {s(0), s(-kPi / 2), s(0.40), s(0)},
            {s(0), s(kPi / 2), s(0), s(0)},
            {s(0), s(0), s(0.126), s(0)}}},
          s(0),
          {s(-170 * kDeg), s(-120 * kDeg), s(-170 * kDeg), s(-120 * kDeg), s(-170 * kDeg),
           s(-120 * kDeg), s(-175 * kDeg)},
          {s(170 * kDeg), s(120 * kDeg), s(170 * kDeg), s(120 * kDeg), s(170 * kDeg), s(120 * kDeg),
           s(175 * kDeg)},
          {s(98 * kDeg), s(98 * kDeg), s(100 * kDeg), s(130 * kDeg), s(140 * kDeg), s(180 * kDeg),
           s(180 * kDeg)},
          {s(176), s(176), s(110), s(110), s(110), s(40), s(40)}};
}

/// Franka Emika Panda, modified DH (Franka's control_parameters page), flange 0.107. Limits from
/// franka_description joint_limits.yaml; torques 87 ×4, 12 ×3 N·m; 2.175/2.61 rad/s.
template <typename Scalar>
ArmModel<Scalar, 7> franka_panda() {
  auto s = [](double v) { return static_cast<Scalar>(v); };
  return {"franka_panda",
          DhConvention::modified,
          {{{s(0), s(0), s(0.333), s(0)},
            {s(0), s(-kPi / 2), s(0), s(0)},
            {s(0), s(kPi / 2), s(0.316), s(0)},
            {s(0.0825), s(kPi / 2), s(0), s(0)},
            {s(-0.0825), s(-kPi / 2), s(0.384), s(0)},
            {s(0), s(kPi / 2), s(0), s(0)},
            {s(0.088), s(kPi / 2), s(0), s(0)}}},
          s(0.107),
          {s(-2.8973), s(-1.7628), s(-2.8973), s(-3.0718), s(-2.8973), s(-0.0175), s(-2.8973)},
          {s(2.8973), s(1.7628), s(2.8973), s(-0.0698), s(2.8973), s(3.7525), s(2.8973)},
          {s(2.175), s(2.175), s(2.175), s(2.175), s(2.61), s(2.61), s(2.61)},
          {s(87), s(87), s(87), s(87), s(12), s(12), s(12)}};
}

}  // namespace arm_models
}  // namespace wiper
