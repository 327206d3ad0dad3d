// The control loop (the board's whole tick) against a scripted link: what it asks of the link,
// what it sends in each of the link's states, its own faults and their reset, the requests.
#include "algo/control/control_loop.hpp"

#include <array>
#include <cmath>

#include "algo/control/lwr4_cell.hpp"
#include "stroke_models.hpp"
#include "unit_test.hpp"

namespace {

using wiper::LoopRequest;
using wiper::Status;
using Loop = wiper::ControlLoop<float, 16, 4, 4>;
using Joints = std::array<float, 7>;

// The link as a script: what it reports this cycle, and what the loop asked and sent.
struct ScriptedLink {
  struct Requests {
    bool enable = false;
    bool fault_reset = false;
    bool hold = false;
    bool setpoint_synced = false;
  };

  void begin_cycle(const Requests& requests) { asked = requests; }
  bool answered() const { return answering; }
  bool active() const { return is_active; }
  bool fault() const { return is_fault; }
  const Joints& position_rad() const { return q; }
  const Joints& velocity_rad_s() const { return dq; }
  const Joints& applied_torque_nm() const { return applied; }
  const Joints& sensed_torque_nm() const { return sensed; }
  Status send(const Joints& torque_nm, bool torque_off) {
    sent = torque_nm;
    sent_torque_off = torque_off;
    ++sends;
    return Status::ok;
  }

  bool answering = true;
  bool is_active = false;
  bool is_fault = false;
  Joints q{0.0f, -0.73f, 0.0f, 1.48f, 0.0f, -0.94f, 0.0f};  // tool down over the table
  Joints dq{};
  Joints applied{};
  Joints sensed{};
  Requests asked{};
  Joints sent{};
  bool sent_torque_off = false;
  int sends = 0;
};
static_assert(wiper::JointLink<ScriptedLink>);

Loop g_loop;  // large: static, as on the board

Loop::Vector vector_of(const Joints& a) {
  return Eigen::Map<const Loop::Vector>(a.data());
}

// The gravity torque at the link's posture (what HOLD at rest must command).
Joints gravity_at(const ScriptedLink& link) {
  const auto g = wiper::Lwr4Cell<float>::dynamics().value().gravity(
      vector_of(link.q), Eigen::Vector3f(0.0f, 0.0f, -9.81f));
  Joints out{};
  for (std::size_t j = 0; j < out.size(); ++j) {
    out[j] = g(static_cast<Eigen::Index>(j));
  }
  return out;
}

bool all_zero(const Joints& a) {
  for (const float v : a) {
    if (v != 0.0f) {
      return false;
    }
  }
  return true;
}

// One cycle as the board runs it: the tick, then the loop's background (the deferred
// interrupt's damping design).
const Loop::Tick& cycle(ScriptedLink& link, LoopRequest request = LoopRequest::none,
                        bool hold = false, const Loop::Plan* plan = nullptr) {
  const Loop::Tick& tick = g_loop.tick(link, request, hold, plan);
  (void)g_loop.background();
  return tick;
}

// The link comes up as the bus protocol has it: answering, not yet active, until the loop has
// synced its set-point to the pose; then ACTIVE.
void power_up(ScriptedLink& link) {
  link.is_active = false;
  for (int k = 0; k < 3; ++k) {
    (void)cycle(link);
  }
  CHECK(link.asked.setpoint_synced);
  link.is_active = true;
}

void configure() {
  CHECK_EQUAL(Status::ok, g_loop.configure(wiper::Lwr4Cell<float>::dynamics().value(),
                                           wiper::Lwr4Cell<float>::default_table(), {}));
}

}  // namespace

TEST_GROUP(ControlLoop){};

TEST(ControlLoop, UntilTheLinkIsActiveNoTorqueAndTheSetPointFollowsThePose) {
  configure();
  ScriptedLink link;
  const Loop::Tick& tick = cycle(link, LoopRequest::none, false);
  CHECK(!tick.law_ran);
  CHECK(!g_loop.started());
  CHECK(all_zero(link.sent));
  CHECK(!link.sent_torque_off);  // the link's own mode goes out
  CHECK(!link.asked.enable);     // not before the law can take over
  CHECK(!link.asked.fault_reset);
  // The pose answered: the background designed the damping on it, which the next cycle takes
  // in, so the law restarts on the pose; the cycle after tells the link it may activate
  // without a jump.
  cycle(link, LoopRequest::none, false);
  CHECK(!link.asked.setpoint_synced);  // no damping yet when it began
  CHECK(!link.asked.enable);
  cycle(link, LoopRequest::none, true);
  CHECK(link.asked.setpoint_synced);
  CHECK(link.asked.enable);
  CHECK(link.asked.hold);  // the application's HOLD passes through
  link.answering = false;
  cycle(link, LoopRequest::none, false);
  cycle(link, LoopRequest::none, false);
  CHECK(!link.asked.setpoint_synced);  // nothing measured: nothing to sync to
  // TEACH and EXECUTE need torque.
  CHECK_EQUAL(Status::invalid_state, cycle(link, LoopRequest::teach, false).request);
  CHECK_EQUAL(Status::invalid_state, cycle(link, LoopRequest::execute, false).request);
}

TEST(ControlLoop, ActiveItHoldsAtRestWithTheGravityTorque) {
  configure();
  ScriptedLink link;
  link.applied = gravity_at(link);
  power_up(link);  // the torque ramps from what the joints apply
  for (int k = 0; k < 20; ++k) {
    const Loop::Tick& tick = cycle(link, LoopRequest::none, false);
    CHECK(tick.law_ran);
    CHECK(tick.answered);
  }
  CHECK(g_loop.started());
  CHECK(!link.sent_torque_off);
  const Joints g = gravity_at(link);
  for (std::size_t j = 0; j < g.size(); ++j) {
    DOUBLES_EQUAL(g[j], link.sent[j], 1e-3);
  }
  CHECK_EQUAL(Status::ok, cycle(link, LoopRequest::teach, false).request);
  CHECK(g_loop.last_tick().law.mode == wiper::ImpedanceMode::teach);
  // An execute request without a plan is refused, nothing else changes.
  CHECK_EQUAL(Status::invalid_state, cycle(link, LoopRequest::execute, false).request);
  CHECK(g_loop.last_tick().law.mode == wiper::ImpedanceMode::teach);
}

TEST(ControlLoop, AStateTheLawRefusesFaultsTheLoopUntilAReset) {
  configure();
  ScriptedLink link;
  link.applied = gravity_at(link);
  power_up(link);
  cycle(link, LoopRequest::none, false);
  link.q[3] = std::nanf("");
  const Loop::Tick& refused = cycle(link, LoopRequest::none, false);
  CHECK(refused.law_failed);
  CHECK(g_loop.faulted());
  CHECK(all_zero(link.sent));
  CHECK(link.sent_torque_off);
  // The state is good again, the link still ACTIVE: no torque until a reset.
  link.q[3] = 1.48f;
  for (int k = 0; k < 5; ++k) {
    cycle(link, LoopRequest::none, false);
    CHECK(all_zero(link.sent));
    CHECK(link.sent_torque_off);
  }
  cycle(link, LoopRequest::fault_reset, false);
  CHECK(!link.asked.enable);  // a reset edge goes with torque off
  CHECK(link.asked.fault_reset);
  CHECK(!g_loop.faulted());
}

TEST(ControlLoop, TheLinksFaultCommandsNoTorqueAndOnlyAResetOutOfItClearsIt) {
  configure();
  ScriptedLink link;
  link.applied = gravity_at(link);
  power_up(link);
  cycle(link, LoopRequest::none, false);
  link.is_active = false;
  link.is_fault = true;
  cycle(link, LoopRequest::none, false);
  CHECK(g_loop.faulted());
  CHECK(!g_loop.started());
  CHECK(all_zero(link.sent));
  CHECK(link.sent_torque_off);
  cycle(link, LoopRequest::fault_reset, false);
  CHECK(g_loop.faulted());  // the link is still in FAULT
  link.is_fault = false;
  cycle(link, LoopRequest::fault_reset, false);
  CHECK(!g_loop.faulted());
}

TEST(ControlLoop, APlanExecutesAndWhenItIsDoneTheLawHolds) {
  configure();
  ScriptedLink link;
  link.applied = gravity_at(link);
  power_up(link);
  const wiper::Point2<float> tool = cycle(link, LoopRequest::none, false).law.tool_plane.head<2>();
  // One copy whose stroke starts where the tool is, unbraked: the scripted arm never moves, and
  // the plan still ends after one period and the filter's settling.
  const auto models = wiper::test::synthetic_stroke_models<float, 16>();
  const wiper::Point2<float> anchor(models[0].evaluate(0.0f), models[1].evaluate(0.0f));
  const std::array<wiper::ExecutionCopy<float>, 1> copies{{{tool, 0.0f, 1.0f, 0, 0}}};
  wiper::TrajectoryGeneratorParameters<float> generator;
  generator.oscillator.step = 0.001f / 0.5f;
  generator.oscillator.braking_gain = 0.0f;
  static Loop::Plan plan;
  CHECK_EQUAL(Status::ok, plan.prepare(models, generator, copies, {}, anchor));
  CHECK_EQUAL(Status::ok, cycle(link, LoopRequest::execute, false, &plan).request);
  CHECK(g_loop.last_tick().law.mode == wiper::ImpedanceMode::execute);
  int ticks = 0;
  while (g_loop.controller().executing() && ticks < 5000) {
    cycle(link, LoopRequest::none, false);
    ++ticks;
  }
  CHECK_TEXT(!g_loop.controller().executing(), "the plan ends");
  CHECK(ticks > 400);  // one period of 500 ticks, less the filter's lead
  const auto& last_stroke = g_loop.last_tick().law.tool_plane;
  const wiper::Point2<float> ended = last_stroke.head<2>();
  const float height = last_stroke.z();
  cycle(link, LoopRequest::none, false);
  CHECK(g_loop.last_tick().law.mode == wiper::ImpedanceMode::hold);
  // It holds off the table: lift_at_end_m above where the last stroke ended, nowhere else.
  const auto held = g_loop.controller().impedance().target().position;
  const auto plane = g_loop.controller().table().to_plane(held);
  DOUBLES_EQUAL(ended.x(), plane.x(), 1e-4);
  DOUBLES_EQUAL(ended.y(), plane.y(), 1e-4);
  DOUBLES_EQUAL(height + wiper::ImpedanceParameters<float>{}.lift_at_end_m, plane.z(), 1e-4);
}

TEST(ControlLoop, TheDampingIsDesignedInTheBackgroundAtItsOwnRate) {
  configure();
  ScriptedLink link;
  link.applied = gravity_at(link);
  power_up(link);
  // Ticks alone never design: without the background the damping stays as it was, however the
  // pose moves.
  const Loop::Controller::Impedance::Matrix6 before = g_loop.controller().impedance().damping();
  for (int k = 0; k < 30; ++k) {
    link.q[1] = -0.73f + 0.01f * static_cast<float>(k);
    (void)g_loop.tick(link, LoopRequest::none, false);
  }
  CHECK(g_loop.controller().impedance().damping() == before);
  CHECK(g_loop.background_due());
  CHECK(g_loop.background());  // the newest request only
  CHECK(!g_loop.background_due());
  // One design per kDampingPeriodTicks ticks, taken in by the tick after it.
  int designs = 0;
  for (std::uint32_t k = 0; k < 10 * Loop::kDampingPeriodTicks; ++k) {
    (void)g_loop.tick(link, LoopRequest::none, false);
    designs += g_loop.background() ? 1 : 0;
  }
  CHECK_EQUAL(10, designs);
  (void)g_loop.tick(link, LoopRequest::none, false);
  // It is the design for the pose the tick measured and the stiffness in effect (HOLD's):
  // designed here again, independently of the loop.
  const Loop::Vector q = vector_of(link.q);
  Loop::Controller::Damping expected;
  CHECK_EQUAL(Status::ok,
              g_loop.controller().design_damping(g_loop.controller().damping_request(q), expected));
  CHECK(g_loop.controller().impedance().damping().isApprox(expected.damping, 1e-6f));
  CHECK(!(g_loop.controller().impedance().damping() == before));
}

TEST(ControlLoop, ANewTableFrameAndForceAreTakenAtTheNextTickWhileTheLawHolds) {
  configure();
  ScriptedLink link;
  link.applied = gravity_at(link);
  power_up(link);
  for (int k = 0; k < 20; ++k) {
    (void)cycle(link);
  }
  const Eigen::Vector3f before = g_loop.last_tick().law.tool_plane;
  const Joints held = link.sent;
  // The default table moved 0.1 m along the base's x (its plane y axis) and pressing 15 N.
  Loop::Reconfiguration change;
  change.origin = wiper::Lwr4Cell<float>::default_table_origin() + Eigen::Vector3f(0.1f, 0, 0);
  change.normal = Eigen::Vector3f::UnitZ();
  change.x_axis = Eigen::Vector3f(0.0f, -1.0f, 0.0f);
  change.normal_force_n = 15.0f;
  g_loop.reconfigure(change);
  CHECK_EQUAL(0U, g_loop.reconfiguration().taken);  // not before the tick
  const Loop::Tick& tick = cycle(link);
  CHECK_EQUAL(1U, g_loop.reconfiguration().taken);
  CHECK_EQUAL(Status::ok, g_loop.reconfiguration().status);
  CHECK(tick.law_ran && !g_loop.faulted());
  // The same pose seen from the new frame; the law still holds it (the torque as before).
  DOUBLES_EQUAL(before.x(), tick.law.tool_plane.x(), 1e-4);
  DOUBLES_EQUAL(before.y() - 0.1f, tick.law.tool_plane.y(), 1e-4);
  DOUBLES_EQUAL(before.z(), tick.law.tool_plane.z(), 1e-4);
  for (std::size_t j = 0; j < held.size(); ++j) {
    DOUBLES_EQUAL(held[j], link.sent[j], 1e-2);
  }
  DOUBLES_EQUAL(15.0f, g_loop.controller().impedance().parameters().execute.normal_force_n, 0.0f);
  // A frame that is none (its x axis along its normal) is refused; the law runs on as it was.
  change.x_axis = change.normal;
  g_loop.reconfigure(change);
  const Loop::Tick& refused = cycle(link);
  CHECK_EQUAL(2U, g_loop.reconfiguration().taken);
  CHECK_EQUAL(Status::degenerate_input, g_loop.reconfiguration().status);
  CHECK(refused.law_ran && !g_loop.faulted());
  DOUBLES_EQUAL(before.y() - 0.1f, refused.law.tool_plane.y(), 1e-4);
}
