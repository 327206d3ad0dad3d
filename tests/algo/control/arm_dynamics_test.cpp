#include "algo/control/arm_dynamics.hpp"

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <limits>

#include "algo/control/arm_models.hpp"
#include "arm_postures.hpp"
#include "unit_test.hpp"
#include "xorshift.hpp"

// Every expectation here is computed another way than the code under test: from the potential
// and kinetic energy by finite differences of the forward kinematics, from textbook closed
// forms, from the URDFs' own joints and inertials, from Gaz et al.'s closed-form g(q).

namespace {

using Dyn = wiper::ArmDynamics<double, 7>;
using Chain = Dyn::Chain;
using Vector = Dyn::Vector;
using Vector3 = Dyn::Vector3;
using Matrix3 = Dyn::Matrix3;
using MassMatrix = Dyn::MassMatrix;

const Vector3 kGravity(0.0, 0.0, -9.81);

using Table = wiper::ArmInertia<double, 7>;

Table table_of(int arm) {
  namespace m = wiper::arm_models;
  return arm == 0   ? m::kuka_lwr4_inertia<double>()
         : arm == 1 ? m::kuka_iiwa7_inertia<double>()
                    : m::franka_panda_inertia<double>();
}

Dyn make(int arm) {
  namespace m = wiper::arm_models;
  const auto model = arm == 0   ? m::kuka_lwr4<double>()
                     : arm == 1 ? m::kuka_iiwa7<double>()
                                : m::franka_panda<double>();
  return Dyn::create(model, table_of(arm)).value();
}

Vector random_q(const Chain& chain, wiper::test::Xorshift32& rng) {
  Vector q;
  for (std::size_t k = 0; k < 7; ++k) {
    const double low = chain.model().position_min_rad[k];
    const double high = chain.model().position_max_rad[k];
    q(static_cast<int>(k)) = low + (high - low) * rng.unit();
  }
  return q;
}

Vector random_qd(const Chain& chain, wiper::test::Xorshift32& rng) {
  Vector qd;
  for (std::size_t k = 0; k < 7; ++k) {
    qd(static_cast<int>(k)) = chain.model().velocity_max_rad_s[k] * rng.signed_unit();
  }
  return qd;
}

Matrix3 tensor(const wiper::LinkInertia<double>& link) {
  Matrix3 m;
  m << link.ixx, link.ixy, link.ixz, link.ixy, link.iyy, link.iyz, link.ixz, link.iyz, link.izz;
  return m;
}

Vector3 com_in_base(const Chain::Frames& frames, const wiper::LinkInertia<double>& link,
                    std::size_t k) {
  const Vector3 c(link.com_m[0], link.com_m[1], link.com_m[2]);
  return frames[k].block<3, 3>(0, 0) * c + frames[k].block<3, 1>(0, 3);
}

Vector3 payload_in_base(const Chain& chain, const Chain::Frames& frames, const Vector3& offset) {
  const Chain::Transform flange = chain.flange_pose(frames);
  return flange.block<3, 3>(0, 0) * offset + flange.block<3, 1>(0, 3);
}

// V(q) = −Σ m_i g·c_i(q) (plus the payload's point mass), from the table and FK alone.
double potential(const Dyn& dyn, const Table& table, const Vector& q, const Vector3& g,
                 double payload_mass, const Vector3& payload_offset) {
  Chain::Frames frames;
  dyn.chain().link_frames(q, frames);
  double v = 0.0;
  for (std::size_t k = 0; k < 7; ++k) {
    const auto& link = table.links[k];
    v -= link.mass_kg * g.dot(com_in_base(frames, link, k));
  }
  return v - payload_mass * g.dot(payload_in_base(dyn.chain(), frames, payload_offset));
}

// max_i |g_i(q) − ∂V/∂q_i| by central differences.
double gravity_gradient_error(const Dyn& dyn, const Table& table, const Vector& q,
                              double payload_mass, const Vector3& payload_offset) {
  const Vector g = dyn.gravity(q, kGravity);
  const double h = 1e-6;
  double worst = 0.0;
  for (int i = 0; i < 7; ++i) {
    Vector plus = q;
    Vector minus = q;
    plus(i) += h;
    minus(i) -= h;
    const double dv = (potential(dyn, table, plus, kGravity, payload_mass, payload_offset) -
                       potential(dyn, table, minus, kGravity, payload_mass, payload_offset)) /
                      (2 * h);
    worst = std::fmax(worst, std::fabs(g(i) - dv));
  }
  return worst;
}

// Σ ½ m |v_c|² + ½ ωᵀ I ω (plus the payload's ½ m |v|²), with v_c and ω from central
// differences of the link frames along q̇ — no Jacobian, no dynamics code.
double kinetic_energy(const Dyn& dyn, const Table& table, const Vector& q, const Vector& qd,
                      double payload_mass, const Vector3& payload_offset) {
  const double h = 1e-6;
  Chain::Frames at;
  Chain::Frames plus;
  Chain::Frames minus;
  dyn.chain().link_frames(q, at);
  dyn.chain().link_frames(q + h * qd, plus);
  dyn.chain().link_frames(q - h * qd, minus);
  double energy = 0.0;
  for (std::size_t k = 0; k < 7; ++k) {
    const auto& link = table.links[k];
    const Vector3 v = (com_in_base(plus, link, k) - com_in_base(minus, link, k)) / (2 * h);
    const Matrix3 dr = plus[k].block<3, 3>(0, 0) * minus[k].block<3, 3>(0, 0).transpose();
    const Vector3 w =
        Vector3(dr(2, 1) - dr(1, 2), dr(0, 2) - dr(2, 0), dr(1, 0) - dr(0, 1)) / (4 * h);
    const Matrix3 r = at[k].block<3, 3>(0, 0);
    energy +=
        0.5 * link.mass_kg * v.squaredNorm() + 0.5 * w.dot(r * tensor(link) * r.transpose() * w);
  }
  const Vector3 vp = (payload_in_base(dyn.chain(), plus, payload_offset) -
                      payload_in_base(dyn.chain(), minus, payload_offset)) /
                     (2 * h);
  return energy + 0.5 * payload_mass * vp.squaredNorm();
}

// M = Σ m Jvᵀ Jv + Jωᵀ (R I Rᵀ) Jω, with each link's COM Jacobian built from the joint axes.
void mass_matrix_from_jacobians(const Dyn& dyn, const Table& table, const Vector& q,
                                MassMatrix& out) {
  Chain::Frames frames;
  dyn.chain().link_frames(q, frames);
  out.setZero();
  for (std::size_t k = 0; k < 7; ++k) {
    const auto& link = table.links[k];
    const Vector3 c = com_in_base(frames, link, k);
    Eigen::Matrix<double, 3, 7> jv = Eigen::Matrix<double, 3, 7>::Zero();
    Eigen::Matrix<double, 3, 7> jw = Eigen::Matrix<double, 3, 7>::Zero();
    for (int j = 0; j <= static_cast<int>(k); ++j) {
      Vector3 axis;
      Vector3 point;
      dyn.chain().joint_axis(frames, j, axis, point);
      jv.col(j) = axis.cross(c - point);
      jw.col(j) = axis;
    }
    const Matrix3 r = frames[k].block<3, 3>(0, 0);
    out += link.mass_kg * jv.transpose() * jv +
           jw.transpose() * (r * tensor(link) * r.transpose()) * jw;
  }
}

// c_k = Σ_ij Γ_ijk q̇_i q̇_j, Γ_ijk = ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k), with ∂M/∂q by
// central differences of mass_matrix.
Vector christoffel_coriolis(const Dyn& dyn, const Vector& q, const Vector& qd) {
  const double h = 1e-6;
  std::array<MassMatrix, 7> dm;
  for (int i = 0; i < 7; ++i) {
    Vector plus = q;
    Vector minus = q;
    plus(i) += h;
    minus(i) -= h;
    MassMatrix mp;
    MassMatrix mm;
    dyn.mass_matrix(plus, mp);
    dyn.mass_matrix(minus, mm);
    dm[static_cast<std::size_t>(i)] = (mp - mm) / (2 * h);
  }
  Vector c = Vector::Zero();
  for (int k = 0; k < 7; ++k) {
    for (int i = 0; i < 7; ++i) {
      for (int j = 0; j < 7; ++j) {
        const double gamma =
            0.5 * (dm[static_cast<std::size_t>(i)](k, j) + dm[static_cast<std::size_t>(j)](k, i) -
                   dm[static_cast<std::size_t>(k)](i, j));
        c(k) += gamma * qd(i) * qd(j);
      }
    }
  }
  return c;
}

const auto qa = wiper::test::posture_qa;
const auto qr = wiper::test::posture_qr;
Vector q3() {
  Vector q;
  q << 0.7, 0.9, -1.1, -1.3, -0.6, 1.2, 2.0;
  return q;
}
Vector vec(const std::array<double, 7>& v) {
  Vector out;
  for (std::size_t k = 0; k < 7; ++k) {
    out(static_cast<int>(k)) = v[k];
  }
  return out;
}

// Small chains for the closed forms: revolute joints, generous limits.
template <int N>
wiper::ArmModel<double, N> planar_model(wiper::DhConvention convention,
                                        const std::array<double, static_cast<std::size_t>(N)>& a) {
  wiper::ArmModel<double, N> model{};
  model.name = "planar";
  model.convention = convention;
  for (std::size_t k = 0; k < static_cast<std::size_t>(N); ++k) {
    model.rows[k] = {a[k], 0.0, 0.0, 0.0};
    model.position_min_rad[k] = -10.0;
    model.position_max_rad[k] = 10.0;
    model.velocity_max_rad_s[k] = 10.0;
    model.torque_max_nm[k] = 100.0;
  }
  model.flange_d = 0.0;
  return model;
}

wiper::LinkInertia<double> rod(double mass, double x, double izz) {
  // A flat bar in the x-y plane: ixx small, iyy = izz (any physical tensor would do).
  return {mass, {x, 0.0, 0.0}, 0.2 * izz, izz, izz, 0.0, 0.0, 0.0};
}

}  // namespace

TEST_GROUP(ArmDynamics){};

TEST(ArmDynamics, LinkFramesEndAtTheFlangeAndTheirAxesGiveTheJacobian) {
  wiper::test::Xorshift32 rng = wiper::test::Xorshift32::from_seed(11);
  for (int arm = 0; arm < 3; ++arm) {
    const Dyn dyn = make(arm);
    const Vector q = random_q(dyn.chain(), rng);
    Chain::Frames frames;
    dyn.chain().link_frames(q, frames);
    CHECK((dyn.chain().flange_pose(frames) - dyn.chain().forward(q)).cwiseAbs().maxCoeff() < 1e-15);
    Chain::Jacobian j;
    dyn.chain().jacobian(q, j);
    Vector3 axis;
    Vector3 point;
    dyn.chain().joint_axis(frames, 6, axis, point);
    CHECK((j.block<3, 1>(3, 6) - axis).norm() < 1e-15);
    CHECK(std::fabs(axis.norm() - 1.0) < 1e-12);
  }
}

TEST(ArmDynamics, GravityIsTheGradientOfThePotentialEnergy) {
  wiper::test::Xorshift32 rng = wiper::test::Xorshift32::from_seed(2024);
  for (int arm = 0; arm < 3; ++arm) {
    const Dyn dyn = make(arm);
    for (int trial = 0; trial < 6; ++trial) {
      const Vector q = random_q(dyn.chain(), rng);
      CHECK(gravity_gradient_error(dyn, table_of(arm), q, 0.0, Vector3::Zero()) < 1e-6);
    }
  }
  // With a payload: 1.5 kg off-centre in the flange frame (the LWR's flange is 0.078 m beyond
  // its last DH frame).
  Dyn dyn = make(0);
  const Vector3 offset(0.02, -0.01, 0.1);
  CHECK_EQUAL(wiper::Status::ok, dyn.set_payload(1.5, offset));
  for (int trial = 0; trial < 4; ++trial) {
    const Vector q = random_q(dyn.chain(), rng);
    CHECK(gravity_gradient_error(dyn, table_of(0), q, 1.5, offset) < 1e-6);
  }
}

TEST(ArmDynamics, GravityFromTheDhTablesMatchesEachUrdfChainDirectly) {
  // g(q) from each URDF's own joint origins, axes and <inertial>s (no DH table, no frame
  // mapping; the commits named in arm_models.hpp), g = 9.81 m/s² along −z, evaluated offline by
  // a short pure-Python script as τ_i = −z_i · Σ_{j>=i} (c_j − p_i) × m_j g: a mistake in moving
  // a COM or tensor into the DH frames shows here.
  const Dyn lwr4 = make(0);
  const Dyn iiwa7 = make(1);
  const std::array<Vector, 3> qs = {qa(), qr(), q3()};
  const std::array<Vector, 3> lwr4_expected = {
      vec({0, -5.468205252, -0.885148156, 12.770368390, 0.257477512, -0.747485592, 0}),
      vec({0, 9.059326879, 0, 14.248044000, 0, 0, 0}),
      vec({0, -32.122343735, -10.081446876, 9.988637987, -0.781105018, 0.086053752, 0})};
  const std::array<Vector, 3> iiwa7_expected = {
      vec({0, -5.737906840, -0.971026738, 15.765511601, -0.224415814, -0.331061484, -0.000004831}),
      vec({0, 14.893764898, 0.310568393, 18.145987635, -0.439867452, 0.000008999, 0}),
      vec({0, -45.056113270, -12.508819222, 12.681604685, -0.424515206, 0.038113764,
           -0.000002306})};
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK((lwr4.gravity(qs[k], kGravity) - lwr4_expected[k]).cwiseAbs().maxCoeff() < 1e-8);
    CHECK((iiwa7.gravity(qs[k], kGravity) - iiwa7_expected[k]).cwiseAbs().maxCoeff() < 1e-8);
  }
}

TEST(ArmDynamics, PandaGravityIsWithinTheRetrievalResidualOfGazEtAlsClosedForm) {
  // marcocognetti/FrankaEmikaPandaDynModel matlab/dyn_model_panda/get_GravityVector.m (their
  // identified dynamic coefficients, g0 = 9.80665), evaluated at qa, qr, q3. The physical
  // parameters they retrieved reproduce those coefficients only approximately: over 2000 random
  // q the two differ by at most 0.22 N·m (joint 2). A wrong frame or sign in a link's first
  // moment (m·c up to 0.37 kg·m here, 3.6 N·m) would not fit in 0.25 N·m.
  const Dyn panda = make(2);
  const Vector3 g(0.0, 0.0, -9.80665);
  const std::array<Vector, 3> qs = {qa(), qr(), q3()};
  const std::array<Vector, 3> expected = {
      vec({0, -12.015262, -1.589721, 13.013925, 1.086589, 1.591118, -0.018331}),
      vec({0, -1.738757, -0.668258, 18.523980, 0.715814, 1.671368, 0}),
      vec({0, -36.887259, -16.168584, 13.180701, -0.942004, 0.012683, -0.007229})};
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK((panda.gravity(qs[k], g) - expected[k]).cwiseAbs().maxCoeff() < 0.25);
  }
}

TEST(ArmDynamics, AOneJointPendulumHasItsClosedForm) {
  // Joint about the base z axis, gravity along −y: a mass m at radius l (a = l, COM at the
  // link frame's origin) with its own izz. g = m g l cos q, M = izz + m l², no Coriolis.
  using Dyn1 = wiper::ArmDynamics<double, 1>;
  const double m = 1.7;
  const double l = 0.45;
  const double izz = 0.02;
  const wiper::ArmInertia<double, 1> table{"pendulum", {{rod(m, 0.0, izz)}}, "test", false};
  const Dyn1 dyn = Dyn1::create(planar_model<1>(wiper::DhConvention::standard, {l}), table).value();
  const Vector3 g(0.0, -9.81, 0.0);
  for (const double angle : {-2.0, -0.3, 0.0, 0.8, 1.5707963267948966, 2.9}) {
    const Dyn1::Vector q = Dyn1::Vector::Constant(angle);
    DOUBLES_EQUAL(m * 9.81 * l * std::cos(angle), dyn.gravity(q, g)(0), 1e-12);
    Dyn1::MassMatrix mass;
    dyn.mass_matrix(q, mass);
    DOUBLES_EQUAL(izz + m * l * l, mass(0, 0), 1e-12);
    const Dyn1::Vector qd = Dyn1::Vector::Constant(1.3);
    const Dyn1::Vector qdd = Dyn1::Vector::Constant(-0.7);
    DOUBLES_EQUAL((izz + m * l * l) * -0.7 + m * 9.81 * l * std::cos(angle),
                  dyn.inverse_dynamics(q, qd, qdd, g)(0), 1e-12);
    DOUBLES_EQUAL(0.0, dyn.coriolis(q, qd)(0), 1e-12);
  }
}

TEST(ArmDynamics, APlanarTwoLinkArmHasTheTextbookModelInBothConventions) {
  // Spong, Hutchinson & Vidyasagar, Robot Modeling and Control, §7.4 (two-link planar elbow):
  //   M11 = m1 lc1² + m2 (l1² + lc2² + 2 l1 lc2 cos q2) + I1 + I2
  //   M12 = m2 (lc2² + l1 lc2 cos q2) + I2,  M22 = m2 lc2² + I2
  //   h = −m2 l1 lc2 sin q2,  C q̇ = (h q̇2² + 2 h q̇1 q̇2, −h q̇1²)
  //   g1 = (m1 lc1 + m2 l1) g cos q1 + m2 lc2 g cos(q1 + q2),  g2 = m2 lc2 g cos(q1 + q2)
  using Dyn2 = wiper::ArmDynamics<double, 2>;
  const double m1 = 2.3, m2 = 1.4, l1 = 0.5, l2 = 0.4, lc1 = 0.22, lc2 = 0.17, i1 = 0.05, i2 = 0.03,
               gn = 9.81;
  // Standard DH puts link i's frame at its far end, modified at its joint.
  const wiper::ArmInertia<double, 2> standard_table{
      "two_link", {{rod(m1, lc1 - l1, i1), rod(m2, lc2 - l2, i2)}}, "test", false};
  const wiper::ArmInertia<double, 2> modified_table{
      "two_link", {{rod(m1, lc1, i1), rod(m2, lc2, i2)}}, "test", false};
  const Dyn2 standard =
      Dyn2::create(planar_model<2>(wiper::DhConvention::standard, {l1, l2}), standard_table)
          .value();
  const Dyn2 modified =
      Dyn2::create(planar_model<2>(wiper::DhConvention::modified, {0.0, l1}), modified_table)
          .value();
  const Vector3 g(0.0, -gn, 0.0);
  for (const auto& [a1, a2, v1, v2] :
       {std::array<double, 4>{0.3, -1.1, 0.7, -1.9}, std::array<double, 4>{-2.0, 2.4, -1.5, 0.4},
        std::array<double, 4>{1.2, 0.0, 2.0, 1.0}}) {
    const Dyn2::Vector q(a1, a2);
    const Dyn2::Vector qd(v1, v2);
    const double c2 = std::cos(a2);
    Dyn2::MassMatrix expected_m;
    expected_m(0, 0) = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + i1 + i2;
    expected_m(0, 1) = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
    expected_m(1, 0) = expected_m(0, 1);
    expected_m(1, 1) = m2 * lc2 * lc2 + i2;
    const double h = -m2 * l1 * lc2 * std::sin(a2);
    const Dyn2::Vector expected_c(h * v2 * v2 + 2 * h * v1 * v2, -h * v1 * v1);
    const Dyn2::Vector expected_g(
        (m1 * lc1 + m2 * l1) * gn * std::cos(a1) + m2 * lc2 * gn * std::cos(a1 + a2),
        m2 * lc2 * gn * std::cos(a1 + a2));
    for (const Dyn2* dyn : {&standard, &modified}) {
      Dyn2::MassMatrix mass;
      dyn->mass_matrix(q, mass);
      CHECK((mass - expected_m).cwiseAbs().maxCoeff() < 1e-12);
      CHECK((dyn->coriolis(q, qd) - expected_c).cwiseAbs().maxCoeff() < 1e-12);
      CHECK((dyn->gravity(q, g) - expected_g).cwiseAbs().maxCoeff() < 1e-12);
      CHECK((dyn->bias(q, qd, g) - expected_c - expected_g).cwiseAbs().maxCoeff() < 1e-12);
    }
  }
}

TEST(ArmDynamics, TheMassMatrixIsSymmetricPositiveDefiniteAndAgreesWithTwoOtherForms) {
  wiper::test::Xorshift32 rng = wiper::test::Xorshift32::from_seed(99);
  for (int arm = 0; arm < 3; ++arm) {
    const Dyn dyn = make(arm);
    for (int trial = 0; trial < 4; ++trial) {
      const Vector q = random_q(dyn.chain(), rng);
      MassMatrix mass;
      dyn.mass_matrix(q, mass);
      CHECK((mass - mass.transpose()).cwiseAbs().maxCoeff() == 0.0);
      const Eigen::LLT<MassMatrix> cholesky(mass);
      CHECK(cholesky.info() == Eigen::Success);
      // Column j is the Newton-Euler torque for q̈ = e_j with no velocity and no gravity.
      double worst = 0.0;
      for (int j = 0; j < 7; ++j) {
        const Vector column =
            dyn.inverse_dynamics(q, Vector::Zero(), Vector::Unit(j), Vector3::Zero());
        worst = std::fmax(worst, (column - mass.col(j)).cwiseAbs().maxCoeff());
      }
      CHECK(worst < 1e-12);
      MassMatrix from_jacobians;
      mass_matrix_from_jacobians(dyn, table_of(arm), q, from_jacobians);
      CHECK((from_jacobians - mass).cwiseAbs().maxCoeff() < 1e-12);
    }
  }
}

TEST(ArmDynamics, HalfQdMQdIsTheKineticEnergyOfTheMovingLinks) {
  wiper::test::Xorshift32 rng = wiper::test::Xorshift32::from_seed(5);
  for (int arm = 0; arm < 3; ++arm) {
    Dyn dyn = make(arm);
    // The Panda carries a payload, so its merge into the last link is checked too.
    const double payload = arm == 2 ? 2.0 : 0.0;
    const Vector3 offset(-0.03, 0.05, 0.12);
    CHECK_EQUAL(wiper::Status::ok, dyn.set_payload(payload, offset));
    for (int trial = 0; trial < 4; ++trial) {
      const Vector q = random_q(dyn.chain(), rng);
      const Vector qd = random_qd(dyn.chain(), rng);
      MassMatrix mass;
      dyn.mass_matrix(q, mass);
      const double from_m = 0.5 * qd.dot(mass * qd);
      const double expected = kinetic_energy(dyn, table_of(arm), q, qd, payload, offset);
      CHECK(expected > 0.0);
      CHECK(std::fabs(from_m - expected) < 1e-8 * expected + 1e-10);
    }
  }
}

TEST(ArmDynamics, BiasMinusGravityIsTheChristoffelCoriolisVector) {
  wiper::test::Xorshift32 rng = wiper::test::Xorshift32::from_seed(77);
  for (int arm = 0; arm < 3; ++arm) {
    const Dyn dyn = make(arm);
    for (int trial = 0; trial < 3; ++trial) {
      const Vector q = random_q(dyn.chain(), rng);
      const Vector qd = random_qd(dyn.chain(), rng);
      const Vector c = dyn.bias(q, qd, kGravity) - dyn.gravity(q, kGravity);
      const Vector expected = christoffel_coriolis(dyn, q, qd);
      CHECK(expected.norm() > 1e-3);  // not trivially zero
      CHECK((c - expected).cwiseAbs().maxCoeff() < 1e-6);
      CHECK((dyn.coriolis(q, qd) - expected).cwiseAbs().maxCoeff() < 1e-6);
    }
  }
}

TEST(ArmDynamics, FloatAgreesWithDouble) {
  namespace m = wiper::arm_models;
  using DynF = wiper::ArmDynamics<float, 7>;
  wiper::test::Xorshift32 rng = wiper::test::Xorshift32::from_seed(3);
  for (int arm = 0; arm < 3; ++arm) {
    const Dyn dyn = make(arm);
    const DynF dyn_f =
        arm == 0 ? DynF::create(m::kuka_lwr4<float>(), m::kuka_lwr4_inertia<float>()).value()
        : arm == 1
            ? DynF::create(m::kuka_iiwa7<float>(), m::kuka_iiwa7_inertia<float>()).value()
            : DynF::create(m::franka_panda<float>(), m::franka_panda_inertia<float>()).value();
    for (int trial = 0; trial < 3; ++trial) {
      const Vector q = random_q(dyn.chain(), rng);
      const Vector qd = random_qd(dyn.chain(), rng);
      const DynF::Vector qf = q.cast<float>();
      const DynF::Vector qdf = qd.cast<float>();
      const DynF::Vector3 gf = kGravity.cast<float>();
      CHECK(
          (dyn_f.gravity(qf, gf).cast<double>() - dyn.gravity(q, kGravity)).cwiseAbs().maxCoeff() <
          1e-4);
      CHECK((dyn_f.bias(qf, qdf, gf).cast<double>() - dyn.bias(q, qd, kGravity))
                .cwiseAbs()
                .maxCoeff() < 1e-4);
      MassMatrix mass;
      DynF::MassMatrix mass_f;
      dyn.mass_matrix(q, mass);
      dyn_f.mass_matrix(qf, mass_f);
      CHECK((mass_f.cast<double>() - mass).cwiseAbs().maxCoeff() < 1e-5);
    }
  }
}

TEST(ArmDynamics, EveryTableIsPhysicalAndSaysWhereItComesFrom) {
  for (int arm = 0; arm < 3; ++arm) {
    const Dyn dyn = make(arm);  // create() would have refused a non-physical tensor
    STRCMP_EQUAL(table_of(arm).source, dyn.source());
    STRCMP_EQUAL(dyn.chain().model().name, dyn.name());
    CHECK_EQUAL(table_of(arm).estimate, dyn.estimate());
  }
  CHECK_TRUE(wiper::arm_models::kuka_lwr4_inertia<double>().estimate);
  CHECK_FALSE(wiper::arm_models::kuka_iiwa7_inertia<double>().estimate);
  CHECK_FALSE(wiper::arm_models::franka_panda_inertia<double>().estimate);
  STRCMP_EQUAL(wiper::arm_models::kuka_lwr4<double>().name,
               wiper::arm_models::kuka_lwr4_inertia<double>().name);
  STRCMP_EQUAL(wiper::arm_models::kuka_iiwa7<double>().name,
               wiper::arm_models::kuka_iiwa7_inertia<double>().name);
  STRCMP_EQUAL(wiper::arm_models::franka_panda<double>().name,
               wiper::arm_models::franka_panda_inertia<double>().name);
}

TEST(ArmDynamics, BadTablesAreRefusedWithTheirStatus) {
  namespace m = wiper::arm_models;
  const auto model = m::kuka_lwr4<double>();
  auto table = m::kuka_lwr4_inertia<double>();
  table.links[3].mass_kg = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(wiper::Status::non_finite_input, Dyn::create(model, table).status());
  table = m::kuka_lwr4_inertia<double>();
  table.links[2].com_m[1] = std::numeric_limits<double>::infinity();
  CHECK_EQUAL(wiper::Status::non_finite_input, Dyn::create(model, table).status());
  table = m::kuka_lwr4_inertia<double>();
  table.links[6].iyz = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(wiper::Status::non_finite_input, Dyn::create(model, table).status());
  table = m::kuka_lwr4_inertia<double>();
  table.links[1].mass_kg = -0.1;
  CHECK_EQUAL(wiper::Status::out_of_range, Dyn::create(model, table).status());
  // Positive definite but against the triangle inequality (ixx > iyy + izz).
  table = m::kuka_lwr4_inertia<double>();
  table.links[4].ixx = 0.1;
  table.links[4].iyy = 0.01;
  table.links[4].izz = 0.01;
  CHECK_EQUAL(wiper::Status::out_of_range, Dyn::create(model, table).status());
  // Indefinite: a product of inertia larger than the moments.
  table = m::kuka_lwr4_inertia<double>();
  table.links[5].ixx = 0.01;
  table.links[5].iyy = 0.01;
  table.links[5].izz = 0.01;
  table.links[5].ixy = 0.011;
  CHECK_EQUAL(wiper::Status::out_of_range, Dyn::create(model, table).status());
  // A negative moment.
  table = m::kuka_lwr4_inertia<double>();
  table.links[0].izz = -0.001;
  CHECK_EQUAL(wiper::Status::out_of_range, Dyn::create(model, table).status());
  // The chain's own refusals come through.
  auto bad_model = model;
  bad_model.rows[0].d = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(wiper::Status::non_finite_input,
              Dyn::create(bad_model, m::kuka_lwr4_inertia<double>()).status());
  // The boundary is physical: a point mass and a thin rod (izz = 0, ixx = iyy).
  table = m::kuka_lwr4_inertia<double>();
  table.links[6] = {0.3, {0.0, 0.0, 0.05}, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  table.links[5] = {0.8, {0.0, 0.0, 0.05}, 0.004, 0.004, 0.0, 0.0, 0.0, 0.0};
  CHECK_EQUAL(wiper::Status::ok, Dyn::create(model, table).status());
}

TEST(ArmDynamics, ABadPayloadIsRefusedAndChangesNothing) {
  Dyn dyn = make(0);
  const Vector q = qa();
  CHECK_EQUAL(wiper::Status::ok, dyn.set_payload(0.8, Vector3(0.0, 0.0, 0.05)));
  const Vector before = dyn.gravity(q, kGravity);
  CHECK_EQUAL(wiper::Status::non_finite_input,
              dyn.set_payload(std::numeric_limits<double>::quiet_NaN(), Vector3::Zero()));
  CHECK_EQUAL(wiper::Status::non_finite_input,
              dyn.set_payload(1.0, Vector3(0.0, std::numeric_limits<double>::infinity(), 0.0)));
  CHECK_EQUAL(wiper::Status::out_of_range, dyn.set_payload(-1.0, Vector3::Zero()));
  CHECK((dyn.gravity(q, kGravity) - before).cwiseAbs().maxCoeff() == 0.0);
  DOUBLES_EQUAL(0.8, dyn.payload_mass(), 0.0);
  // Mass 0 removes it: back to the bare arm.
  CHECK_EQUAL(wiper::Status::ok, dyn.set_payload(0.0, Vector3::Zero()));
  CHECK((dyn.gravity(q, kGravity) - make(0).gravity(q, kGravity)).cwiseAbs().maxCoeff() == 0.0);
}

TEST(ArmDynamics, RotorInertiaAddsToTheDiagonalAndToTauByQddOnly) {
  Dyn dyn = make(0);
  const Dyn bare = make(0);
  const Vector q = qa();
  Vector rotor;
  rotor << 0.24, 0.24, 0.2, 0.2, 0.07, 0.07, 0.06;
  CHECK_EQUAL(wiper::Status::ok, dyn.set_rotor_inertia(rotor));
  Dyn::MassMatrix with;
  Dyn::MassMatrix without;
  dyn.mass_matrix(q, with);
  bare.mass_matrix(q, without);
  Dyn::MassMatrix expected = without;
  expected.diagonal() += rotor;
  CHECK((with - expected).cwiseAbs().maxCoeff() < 1e-12);
  Vector qd;
  Vector qdd;
  qd << 0.3, -0.2, 0.5, 0.1, -0.4, 0.6, 0.2;
  qdd << 1.0, -2.0, 0.5, 0.3, -1.0, 2.0, 0.7;
  const Vector tau = dyn.inverse_dynamics(q, qd, qdd, kGravity);
  const Vector tau_bare = bare.inverse_dynamics(q, qd, qdd, kGravity);
  CHECK((tau - tau_bare - rotor.cwiseProduct(qdd)).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((dyn.bias(q, qd, kGravity) - bare.bias(q, qd, kGravity)).cwiseAbs().maxCoeff() < 1e-12);
  Vector bad = rotor;
  bad(3) = -0.1;
  CHECK_EQUAL(wiper::Status::out_of_range, dyn.set_rotor_inertia(bad));
  bad(3) = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(wiper::Status::non_finite_input, dyn.set_rotor_inertia(bad));
  CHECK(dyn.rotor_inertia() == rotor);
}
