#pragma once

#include <array>
#include <cstdint>

#include "algo/core/status.hpp"
#include "hal/bus/frame.hpp"

namespace wiper::hal::bus {

/// The master's view of the link (docs/bus-protocol.md): INIT → MONITORING → ARMED → ACTIVE ⇄
/// HOLD, and FAULT from anywhere once torque was commanded, latched until a reset edge.
enum class LinkState : std::uint8_t { init, monitoring, armed, active, hold, fault };

const char* to_string(LinkState state);

/// All parameters, in control cycles (1 ms at 1 kHz).
struct LinkParameters {
  std::uint32_t hold_after_missed = 3;         ///< consecutive missed cycles: ACTIVE → HOLD
  std::uint32_t fault_after_missed = 20;       ///< consecutive missed cycles: → FAULT (latched)
  std::uint32_t quality_window = 100;          ///< cycles the answer rate is taken over (<= 128)
  std::uint32_t min_answer_rate_percent = 95;  ///< to arm, to activate, to stay ACTIVE
  std::int32_t torque_ramp_mnm_per_cycle = 1000;  ///< the torque limit's growth after enable
  std::int32_t max_torque_mnm = 200000;           ///< the limit the ramp ends at
};

/// One cycle's facts.
struct LinkInputs {
  bool answered = false;         ///< a valid, fresh state frame arrived this cycle
  bool enable_request = false;   ///< the operator wants torque
  bool fault_reset = false;      ///< the reset signal (its rising edge counts)
  bool hold_request = false;     ///< the application asks for HOLD (a push, a stop)
  bool setpoint_synced = false;  ///< the controller's set-point was re-synced to the measured pose
  bool fault_condition = false;  ///< a fault seen elsewhere (sensor invalid, torque range, e-stop)
};

/// What to command this cycle.
struct LinkOutputs {
  LinkState state = LinkState::init;
  CommandMode mode = CommandMode::torque_off;
  std::int32_t torque_limit_mnm = 0;  ///< |τ| the controller may command now (0 unless ACTIVE)
};

/// The link state machine. Deterministic, no clock of its own: one step() per control cycle.
class LinkStateMachine {
 public:
  /// out_of_range for thresholds out of order (hold < fault), a window of 0 or above 128, a
  /// rate above 100 %, a ramp or a limit <= 0; the machine keeps its parameters then.
  Status configure(const LinkParameters& parameters) {
    if (parameters.hold_after_missed == 0 ||
        parameters.fault_after_missed <= parameters.hold_after_missed ||
        parameters.quality_window == 0 || parameters.quality_window > 128 ||
        parameters.min_answer_rate_percent > 100 || parameters.torque_ramp_mnm_per_cycle <= 0 ||
        parameters.max_torque_mnm <= 0) {
      return Status::out_of_range;
    }
    parameters_ = parameters;
    reset_history();
    state_ = LinkState::init;
    return Status::ok;
  }

  /// Cycles after a reset edge within which the fault must be gone (the arm's answer to it).
  static constexpr std::uint32_t kResetWindowCycles = 20;

  LinkOutputs step(const LinkInputs& in) {
    record(in.answered);
    missed_ = in.answered ? 0 : missed_ + 1;
    const bool reset_edge = in.fault_reset && !reset_level_;
    reset_level_ = in.fault_reset;
    const bool good = quality_good();
    switch (state_) {
      case LinkState::init:
        if (in.answered) {
          state_ = LinkState::monitoring;
        }
        break;
      case LinkState::monitoring:
        if (window_full() && good && !in.fault_condition) {
          state_ = LinkState::armed;
        }
        break;
      case LinkState::armed:
        if (missed_ >= parameters_.hold_after_missed || !good) {
          state_ = LinkState::monitoring;
        } else if (in.enable_request && !in.fault_condition && in.answered) {
          enter_active();
        }
        break;
      case LinkState::active:
        if (in.fault_condition || missed_ >= parameters_.fault_after_missed) {
          state_ = LinkState::fault;
        } else if (missed_ >= parameters_.hold_after_missed || !good || in.hold_request ||
                   !in.enable_request) {
          state_ = LinkState::hold;
          good_since_hold_ = 0;
        }
        break;
      case LinkState::hold:
        // Recovery: the answer rate good for a whole window since HOLD began (a drop below
        // starts the count again), the link answering now, the set-point re-synced.
        good_since_hold_ = good ? good_since_hold_ + 1 : 0;
        if (in.fault_condition || missed_ >= parameters_.fault_after_missed) {
          state_ = LinkState::fault;
        } else if (good_since_hold_ >= parameters_.quality_window && in.answered && missed_ == 0 &&
                   in.setpoint_synced && in.enable_request && !in.hold_request) {
          enter_active();  // recovered: a full window of answers and a re-synced set-point
        }
        break;
      case LinkState::fault:
        // Cleared only by a reset edge with torque off (no enable request), then the fault gone
        // and the arm answering within kResetWindowCycles (the arm clears its own fault at the
        // edge it receives, and says so in its next answer); then back to MONITORING, which
        // must arm again.
        if (reset_edge) {
          reset_cycles_left_ = in.enable_request ? 0 : kResetWindowCycles;
        }
        if (reset_cycles_left_ > 0) {
          --reset_cycles_left_;
          if (!in.enable_request && !in.fault_condition && in.answered) {
            state_ = LinkState::monitoring;
            reset_cycles_left_ = 0;
            reset_history();
          }
        }
        break;
    }
    LinkOutputs out;
    out.state = state_;
    switch (state_) {
      case LinkState::active:
        torque_limit_ = torque_limit_ + parameters_.torque_ramp_mnm_per_cycle;
        torque_limit_ =
            torque_limit_ > parameters_.max_torque_mnm ? parameters_.max_torque_mnm : torque_limit_;
        out.mode = CommandMode::torque;
        out.torque_limit_mnm = first_active_cycle_ ? 0 : torque_limit_;
        first_active_cycle_ = false;
        break;
      case LinkState::hold:
        out.mode = CommandMode::hold_damp;
        break;
      case LinkState::fault:
        out.mode = CommandMode::brake;  // never torque after a fault
        break;
      default:
        out.mode = CommandMode::torque_off;
        break;
    }
    if (state_ != LinkState::active) {
      torque_limit_ = 0;
    }
    return out;
  }

  LinkState state() const { return state_; }
  std::uint32_t consecutive_missed() const { return missed_; }
  /// Answers in the last `quality_window` cycles, in percent of the cycles seen (at most the
  /// window).
  std::uint32_t answer_rate_percent() const {
    const std::uint32_t seen =
        seen_ < parameters_.quality_window ? seen_ : parameters_.quality_window;
    return seen == 0 ? 0 : 100u * answers_in_window() / seen;
  }

 private:
  void enter_active() {
    state_ = LinkState::active;
    torque_limit_ = 0;
    first_active_cycle_ = true;  // the first torque command is τ = 0
  }

  void reset_history() {
    window_ = {};
    answers_ = 0;
    seen_ = 0;
    head_ = 0;
    missed_ = 0;
    good_since_hold_ = 0;
    torque_limit_ = 0;
  }

  // The window is a ring of bits with a running count of the set ones (what leaves the
  // window is subtracted as it is overwritten).
  void record(bool answered) {
    const std::uint32_t word = head_ / 32;
    const std::uint32_t bit = 1u << (head_ % 32);
    if (seen_ >= parameters_.quality_window && (window_[word] & bit) != 0) {
      --answers_;
    }
    window_[word] = answered ? window_[word] | bit : window_[word] & ~bit;
    answers_ += answered ? 1 : 0;
    head_ = head_ + 1 == parameters_.quality_window ? 0 : head_ + 1;
    seen_ = seen_ < 0xFFFFFFFFu ? seen_ + 1 : seen_;
  }

  std::uint32_t answers_in_window() const { return answers_; }

  bool window_full() const { return seen_ >= parameters_.quality_window; }

  bool quality_good() const {
    return 100u * answers_in_window() >=
           parameters_.min_answer_rate_percent *
               (seen_ < parameters_.quality_window ? seen_ : parameters_.quality_window);
  }

  LinkParameters parameters_{};
  LinkState state_ = LinkState::init;
  std::array<std::uint32_t, 4> window_{};
  std::uint32_t head_ = 0;
  std::uint32_t answers_ = 0;
  std::uint32_t seen_ = 0;
  std::uint32_t missed_ = 0;
  std::uint32_t good_since_hold_ = 0;
  std::int32_t torque_limit_ = 0;
  bool first_active_cycle_ = false;
  bool reset_level_ = false;
  std::uint32_t reset_cycles_left_ = 0;  // a reset edge's window for the fault to go
};

}  // namespace wiper::hal::bus
