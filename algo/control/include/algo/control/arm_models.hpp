#pragma once

#include "algo/control/arm_dynamics.hpp"
#include "algo/control/kinematic_chain.hpp"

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

/// The LWR4 elbow up with the tool pointing down in front of it: the seed from which inverse
/// kinematics finds the postures over a table (the start posture, the reach of a plan).
template <typename Scalar>
Eigen::Matrix<Scalar, 7, 1> kuka_lwr4_tool_down() {
  Eigen::Matrix<Scalar, 7, 1> q;
  q << Scalar(0), Scalar(-0.7), Scalar(0), Scalar(1.6), Scalar(0), Scalar(-0.8), Scalar(0);
  return q;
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

/// One LinkInertia from doubles: mass; COM x, y, z; ixx, iyy, izz, ixy, ixz, iyz.
template <typename Scalar>
LinkInertia<Scalar> link_inertia(double m, double cx, double cy, double cz, double ixx, double iyy,
                                 double izz, double ixy, double ixz, double iyz) {
  auto s = [](double v) { return static_cast<Scalar>(v); };
  return {s(m), {s(cx), s(cy), s(cz)}, s(ixx), s(iyy), s(izz), s(ixy), s(ixz), s(iyz)};
}

// Inertia tables, one per arm above, each in that arm's own DH link frames (KinematicChain::
// link_frames). A URDF's link frames are not its DH frames: for each link, X = D_i⁻¹·U_i (DH
// frame and URDF frame, both rigid on link i) was computed at q = 0 and checked constant to
// 1e−15 at five random q, together with the flange pose; then c_DH = X·c_URDF and
// I_DH = R_X·I_URDF·R_Xᵀ. tests/algo/arm_dynamics_test.cpp compares g(q) from these tables
// with g(q) computed straight from each URDF's own joints and <inertial>s.

/// KUKA LWR4(+): an ESTIMATE. The <inertial>s of CentroEPiaggio/kuka-lwr@464d48c
/// lwr_description/model/kuka_lwr.urdf.xacro (the URDF the DH table was checked against) are
/// placeholders: 2.35 kg for links 1–5, 1.1 kg wrist, 0.25 kg tip (13.1 kg), hand-placed COMs,
/// boxes from its cuboid_inertia_def. The identified LWR sets found were not usable per link:
/// Jubien 2014 (ISIR-SYROCO/kukaKDL) gives grouped base parameters, some negative; FloBaRoID's
/// kuka_lwr4_gaz.urdf has non-physical tensors (zero or indefinite); RTB's mdl_lwr cites Gaz
/// 2014 but lists round numbers without saying which are the paper's. Identify before trusting
/// g(q) on a real LWR.
template <typename Scalar>
ArmInertia<Scalar, 7> kuka_lwr4_inertia() {
  return {
      "kuka_lwr4",
      {{link_inertia<Scalar>(2.35, 0, -0.0705, 0.06, 0.01605833333, 0.01394333333, 0.003525, 0, 0,
                             0),
        link_inertia<Scalar>(2.35, 0, 0.06, 0.07, 0.01605833333, 0.003525, 0.01394333333, 0, 0, 0),
        link_inertia<Scalar>(2.35, 0, 0.07, 0.06, 0.01605833333, 0.01394333333, 0.003525, 0, 0, 0),
        link_inertia<Scalar>(2.35, 0, -0.06, 0.07, 0.01605833333, 0.003525, 0.01394333333, 0, 0, 0),
        link_inertia<Scalar>(2.35, 0, -0.066, 0, 0.01486453333, 0.01274953333, 0.003525, 0, 0, 0),
        link_inertia<Scalar>(1.1, 0, 0, 0.0625, 0.002864583333, 0.002864583333, 0.002864583333, 0,
                             0, 0),
        link_inertia<Scalar>(0.25, 0, 0, 0.078, 0.0004166666667, 0.0004166666667, 0.0004166666667,
                             0, 0, 0)}},
      "estimate: CentroEPiaggio/kuka-lwr@464d48c lwr_description/model/kuka_lwr.urdf.xacro "
      "placeholder <inertial>s (2.35/1.1/0.25 kg, hand-placed COMs, boxes), moved to DH frames",
      true};
}

/// KUKA LBR iiwa 7 R800: the <inertial>s of lbr-stack/lbr_fri_ros2_stack@3a77085
/// lbr_description/urdf/iiwa7/iiwa7_description.xacro, a CAD export (fusion2urdf), not an
/// identification; links 1–7 weigh 19.04 kg (23.90 kg with link 0). URDF → DH: links 1, 3, 5
/// turn by ±90° about x; the frames shift by 0.1925, 0.0105, 0.0707 or 0.035 m.
template <typename Scalar>
ArmInertia<Scalar, 7> kuka_iiwa7_inertia() {
  return {"kuka_iiwa7",
          {{link_inertia<Scalar>(3.394011, 0, 0.069201, -0.034819, 0.021383, 0.007563, 0.020403, 0,
                                 0, -0.003797),
            link_inertia<Scalar>(4.031991, 0, 0.029293, 0.086944, 0.031697, 0.03008, 0.009666, 0, 0,
                                 0.005889),
            link_inertia<Scalar>(3.394011, 0, -0.069201, -0.034819, 0.021383, 0.007563, 0.020403, 0,
                                 0, 0.003797),
            link_inertia<Scalar>(4.031989, 0, -0.029293, 0.086944, 0.031695, 0.030079, 0.009665, 0,
                                 0, -0.005889),
            link_inertia<Scalar>(1.529239, 0, 0.116233, -0.029824, 0.008485, 0.003848, 0.007136, 0,
                                 0, -0.002806),
            link_inertia<Scalar>(2.403626, 0, 0.00032, 0.00495, 0.007067, 0.006804, 0.004629, 0, 0,
                                 0.000311),
            link_inertia<Scalar>(0.259474, 3e-06, -2e-06, -0.021218, 0.000171, 0.000171, 0.000299,
                                 0, 0, 0)}},
          "lbr-stack/lbr_fri_ros2_stack@3a77085 lbr_description/urdf/iiwa7/iiwa7_description.xacro "
          "<inertial>s (CAD export, not identified), moved to DH frames",
          false};
}

/// Franka Panda: identified, physically feasible parameters of Gaz, Cognetti, Oliva, Robuffo
/// Giordano, De Luca, "Dynamic Identification of the Franka Emika Panda Robot With Retrieval of
/// Feasible Parameters Using Penalty-Based Optimization", RA-L 2019, supplementary Tables VIII/
/// IX as typed into marcocognetti/FrankaEmikaPandaDynModel@04d453d matlab/ConvertDynPars2VREP/
/// DynPars2VREP.m (inertia about the COM, "barycentral", link-frame axes). They are in Craig's
/// frames, which are also franka_description's URDF frames (X = identity). franka_ros@b2a62ff
/// franka_description/robots/common/inertial.yaml carries the same values except link 1's COM
/// z (−0.04762 for 0): immaterial, it lies along joint 1's axis. Link 1's Ixx, Iyy (0.70) are
/// not identifiable (link 1 only turns about z) and do not enter τ. Their closed-form g(q)
/// agrees with these to 0.22 N·m (the retrieval's residual; tested).
template <typename Scalar>
ArmInertia<Scalar, 7> franka_panda_inertia() {
  return {"franka_panda",
          {{link_inertia<Scalar>(4.970684, 0.003875, 0.002081, 0, 0.70337, 0.70661, 0.009117,
                                 -0.000139, 0.006772, 0.019169),
            link_inertia<Scalar>(0.646926, -0.003141, -0.02872, 0.003495, 0.007962, 0.02811,
                                 0.025995, -0.003925, 0.010254, 0.000704),
            link_inertia<Scalar>(3.228604, 0.027518, 0.039252, -0.066502, 0.037242, 0.036155,
                                 0.01083, -0.004761, -0.011396, -0.012805),
            link_inertia<Scalar>(3.587895, -0.05317, 0.104419, 0.027454, 0.025853, 0.019552,
                                 0.028323, 0.007796, -0.001332, 0.008641),
            link_inertia<Scalar>(1.225946, -0.011953, 0.041065, -0.038437, 0.035549, 0.029474,
                                 0.008627, -0.002117, -0.004037, 0.000229),
            link_inertia<Scalar>(1.666555, 0.060149, -0.014117, -0.010517, 0.001964, 0.004354,
                                 0.005433, 0.000109, -0.001158, 0.000341),
            link_inertia<Scalar>(0.735522, 0.010517, -0.004252, 0.061597, 0.012516, 0.010027,
                                 0.004815, -0.000428, -0.001196, -0.000741)}},
          "Gaz et al. RA-L 2019 identified feasible parameters, "
          "marcocognetti/FrankaEmikaPandaDynModel@04d453d matlab/ConvertDynPars2VREP/"
          "DynPars2VREP.m (= franka_ros@b2a62ff inertial.yaml); Craig DH frames",
          false};
}

/// The drives' rotor inertia as the joints' torque loops leave it, (I + K_T)⁻¹·B, with B =
/// 0.6/0.6/0.5/0.5/0.2/0.2/0.2 kg·m² and K_T = 1.5 … 2.5 from Franka's damping-design code
/// (notes §1.2, code-index id 16183640314). An ESTIMATE and a stand-in for every arm here: no
/// per-joint values were found for the LWR4 or the iiwa. Without it the wrist's few grams of
/// link make the simulated joints far lighter than any geared drive is.
template <typename Scalar>
Eigen::Matrix<Scalar, 7, 1> drive_rotor_inertia() {
  Eigen::Matrix<Scalar, 7, 1> b;
  b << Scalar(0.24), Scalar(0.24), Scalar(0.2), Scalar(0.2), Scalar(0.07), Scalar(0.07),
      Scalar(0.06);
  return b;
}

}  // namespace arm_models
}  // namespace wiper
