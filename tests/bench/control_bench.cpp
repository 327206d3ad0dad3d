// The board's control tick (docs/PERFORMANCE.md), in float as the firmware runs it: the tool's
// kinematics (FK + geometric Jacobian), the bias c(q, q̇)·q̇ + g(q), the impedance law, the plan
// executor with the generator, the damping design (every 10th tick), and the whole tick with
// the bus (receive a state frame, control, send a command frame). Prints, asserts nothing.
// The damping design runs outside the tick (WipingController::redesign_damping).
//
//   host:  control_bench       QEMU: scripts/bench (-icount shift=0: one ns is one instruction)
#include <array>

#include "algo/control/lwr4_cell.hpp"
#include "algo/control/wiping_controller.hpp"
#include "bench.hpp"
#include "hal/bus/joint_bus.hpp"
#include "hal/mock/frame_pipe.hpp"
#include "stroke_models.hpp"

namespace {

constexpr std::size_t kKernels = 25;
using Controller = wiper::WipingController<float, kKernels, 8, 8>;
using Vector = Controller::Vector;
using V3 = Controller::Vector3;

Controller controller;  // large: static, as in the firmware
wiper::hal::mock::FramePipe<4> frame_pipe;

Vector posture(std::uint32_t i) {
  // A wiping posture of the LWR4 (tool down over the table), wobbling a little per call.
  const float wobble = 1e-4f * static_cast<float>(i % 128u < 64u ? i % 64u : 64u - i % 64u);
  Vector q;
  q << wobble, -0.73f, 0.0f, 1.48f + wobble, 0.0f, -0.94f, 0.0f;
  return q;
}

}  // namespace

int main() {
  wiper::board::init();
  wiper::hal::ConsoleStream out(wiper::board::console());
  out << "control tick (float), on " << wiper::board::info().name << '\n';

  const auto dynamics = wiper::Lwr4Cell<float>::dynamics().value();
  const auto table = wiper::Lwr4Cell<float>::default_table();
  WIPER_ASSERT(controller.configure(dynamics, table, {}) == wiper::Status::ok);
  Controller::Damping damping;
  WIPER_ASSERT(controller.design_damping(controller.damping_request(posture(0)), damping) ==
               wiper::Status::ok);
  WIPER_ASSERT(controller.use_damping(damping) == wiper::Status::ok);
  WIPER_ASSERT(controller.start(posture(0), Vector::Zero()) == wiper::Status::ok);
  wiper::TrajectoryGeneratorParameters<float> generator;
  generator.oscillator.step = 0.001f / 2.0f;
  const auto models = wiper::test::synthetic_stroke_models<float, kKernels>();
  const wiper::Point2<float> anchor(models[0].evaluate(0.0f), models[1].evaluate(0.0f));
  const std::array<wiper::ExecutionCopy<float>, 2> copies{
      {{anchor * 0.5f, 0.0f, 0.5f, 0, 0}, {anchor * 0.5f, 0.3f, 0.5f, 0, 0}}};
  static Controller::Executor::Plan plan;
  WIPER_ASSERT(plan.prepare(models, generator, copies, {}, anchor) == wiper::Status::ok);
  WIPER_ASSERT(controller.execute(plan) == wiper::Status::ok);

  auto impedance = wiper::CartesianImpedanceController<float, 7>::create(
                       dynamics.chain(), table, wiper::ImpedanceParameters<float>{})
                       .value();
  Controller::Dynamics::MassMatrix mass;
  dynamics.mass_matrix(posture(0), mass);
  WIPER_ASSERT(impedance.start(posture(0), mass, Vector::Zero(), wiper::ImpedanceMode::execute) ==
               wiper::Status::ok);

  const Vector qd = Vector::Constant(0.1f);
  const Vector sensed = Vector::Constant(2.0f);  // link-side torques: any finite reading
  const V3 gravity(0.0f, 0.0f, -9.81f);
  std::uint32_t i = 0;
  Controller::Impedance::Jacobian jacobian;
  V3 position;
  Controller::Impedance::Matrix3 rotation;
  wiper::bench::measure(out, "  FK + Jacobian at the tool point", 2'000, [&] {
    impedance.tool_kinematics(posture(++i), jacobian, position, rotation);
    wiper::bench::keep(jacobian);
  });
  wiper::bench::measure(out, "  bias c(q, qd) qd + g(q) (Newton-Euler)", 2'000,
                        [&] { wiper::bench::keep(dynamics.bias(posture(++i), qd, gravity)); });
  const Vector bias = dynamics.bias(posture(0), qd, gravity);
  wiper::bench::measure(out, "  impedance law alone (kinematics and bias given)", 2'000, [&] {
    wiper::bench::keep(impedance.step(posture(0), qd, bias, jacobian, position, rotation));
  });
  wiper::bench::measure(out, "  FK + Jacobian + impedance law (with the bias; one FK)", 2'000, [&] {
    const Vector q = posture(++i);
    Controller::Dynamics::Chain::Frames frames;
    dynamics.chain().link_frames(q, frames);
    wiper::tool_point_kinematics(dynamics.chain(), frames, 0.05f, jacobian, position, rotation);
    const Vector b = dynamics.bias(frames, qd, gravity);
    wiper::bench::keep(impedance.step(q, qd, b, jacobian, position, rotation));
  });
  wiper::bench::measure(out, "  damping design: M(q), Lambda, double diagonalisation", 200, [&] {
    const Vector q = posture(++i);
    dynamics.mass_matrix(q, mass);
    wiper::bench::keep(impedance.design_damping(q, mass));
  });
  wiper::bench::measure(out, "  control tick: executor + generator + law", 2'000,
                        [&] { wiper::bench::keep(controller.tick(posture(++i), qd, sensed)); });
  wiper::bench::measure(out, "  background: redesign_damping (every 10 ticks)", 200,
                        [&] { wiper::bench::keep(controller.redesign_damping()); });

  // The whole tick with the bus: the state frame arrives, the law runs, the command goes out.
  using namespace wiper::hal::bus;
  FramedJointBus bus(frame_pipe.first(), FramedJointBus::Streams{},
                     JointLimits::uniform(3000000, 2000000, 200000));
  StateFrame state;
  state.header = {MessageType::state, 0x0102, 1, 0, 0, 0};
  state.joint_valid_mask = 0x7F;
  std::array<std::byte, kMaxFrameBytes> wire{};
  std::uint32_t cycle = 0;
  auto arm_side = [&] {  // the arm's share, measured apart below to subtract it
    ++cycle;
    state.header.sequence = cycle;
    state.header.time_us = cycle * 1000u;
    state.sample_counter = cycle;
    const Vector q = posture(cycle);
    for (std::size_t j = 0; j < kJoints; ++j) {
      state.position_urad[j] = static_cast<std::int32_t>(q(static_cast<int>(j)) * 1e6f);
      state.velocity_urad_s[j] = 100000;
    }
    const std::size_t n = encode(state, wire);
    (void)frame_pipe.second().send(std::span<const std::byte>(wire.data(), n));
    (void)frame_pipe.second().receive(wire);  // drain the command
  };
  wiper::bench::measure(out, "  whole tick: receive state, control tick, send command", 2'000, [&] {
    arm_side();
    JointState received;
    if (bus.receive(received) == Reception::accepted) {
      Vector q;
      Vector v;
      Vector tau;
      for (int j = 0; j < 7; ++j) {
        q(j) = received.position_rad[static_cast<std::size_t>(j)];
        v(j) = received.velocity_rad_s[static_cast<std::size_t>(j)];
        tau(j) = received.torque_nm[static_cast<std::size_t>(j)];
      }
      const auto t = controller.tick(q, v, tau);
      JointCommand command;
      command.mode = CommandMode::torque;
      for (int j = 0; j < 7; ++j) {
        command.torque_nm[static_cast<std::size_t>(j)] = t.ok() ? t->torque(j) : 0.0f;
      }
      (void)bus.send(command, cycle * 1000u);
    }
  });
  wiper::bench::measure(out, "  the arm's share alone (to subtract)", 2'000, arm_side);
  out << "  states accepted " << bus.counters().accepted << ", lost " << bus.counters().lost
      << '\n';
  wiper::board::console().flush();
  return 0;
}
