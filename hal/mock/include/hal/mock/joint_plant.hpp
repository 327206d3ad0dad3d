#pragma once

#include <array>

#include "hal/bus/frame.hpp"

namespace wiper::hal::mock {

/// The mechanics behind the simulated joints (the arm's side of the bus): the joints' motor
/// torques go in, positions, velocities and what the link-side torque sensors read come out. The
/// bus endpoint (SimulatedJoints) owns the protocol, the watchdog and the joints' own torque
/// limits; a plant only integrates.
class JointPlant {
 public:
  using Joints = std::array<float, bus::kJoints>;

  /// Advances by `dt_s` with these motor torques (N·m).
  void advance(const Joints& torque_nm, float dt_s) { do_advance(torque_nm, dt_s); }
  /// Holds every joint where it is (the brakes): velocity zero.
  void brake() { do_brake(); }
  const Joints& position_rad() const { return position(); }
  const Joints& velocity_rad_s() const { return velocity(); }
  /// The link-side torque sensors over the last step: the motor torque less the drive's
  /// friction (the gear sits before the sensor, as in the LWR's joints).
  const Joints& sensed_torque_nm() const { return sensed(); }

 protected:
  JointPlant() = default;
  ~JointPlant() = default;
  JointPlant(const JointPlant&) = default;
  JointPlant& operator=(const JointPlant&) = default;

 private:
  virtual void do_advance(const Joints& torque_nm, float dt_s) = 0;
  virtual void do_brake() = 0;
  virtual const Joints& position() const = 0;
  virtual const Joints& velocity() const = 0;
  virtual const Joints& sensed() const = 0;
};

/// Seven independent joints, q̈ = (τ + τ_ext − b·q̇) / I: enough for the bus's own tests. The
/// rigid-body arm with a table is SimulatedArm.
class IndependentJoints final : public JointPlant {
 public:
  struct Parameters {
    Joints inertia_kg_m2{0.5f, 0.5f, 0.3f, 0.3f, 0.1f, 0.1f, 0.05f};
    Joints friction_nm_s{2.0f, 2.0f, 1.0f, 1.0f, 0.5f, 0.5f, 0.2f};
  };

  IndependentJoints() = default;
  explicit IndependentJoints(const Parameters& parameters) : parameters_(parameters) {}

  /// Pushes a joint from outside (a hand on the arm), N·m for the next step.
  void push(std::size_t joint, float torque_nm) { external_[joint] = torque_nm; }

 private:
  void do_advance(const Joints& torque_nm, float dt_s) override {
    for (std::size_t j = 0; j < bus::kJoints; ++j) {
      sensed_[j] = torque_nm[j] - parameters_.friction_nm_s[j] * dq_[j];
      const float ddq = (sensed_[j] + external_[j]) / parameters_.inertia_kg_m2[j];
      dq_[j] += ddq * dt_s;  // semi-implicit Euler
      q_[j] += dq_[j] * dt_s;
      external_[j] = 0.0f;
    }
  }
  void do_brake() override {
    dq_.fill(0.0f);
    external_.fill(0.0f);
    sensed_.fill(0.0f);
  }
  const Joints& position() const override { return q_; }
  const Joints& velocity() const override { return dq_; }
  const Joints& sensed() const override { return sensed_; }

  Parameters parameters_{};
  Joints q_{};
  Joints dq_{};
  Joints external_{};
  Joints sensed_{};
};

}  // namespace wiper::hal::mock
