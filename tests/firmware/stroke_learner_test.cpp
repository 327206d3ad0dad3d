#include "stroke_learner.hpp"

#include <cmath>

#include "stroke_recorder.hpp"
#include "unit_test.hpp"

namespace {

using wiper::Status;
using wiper::firmware::Primitive;

constexpr double kTwoPi = 6.283185307179586;
wiper::firmware::StrokeLearner g_learner;
wiper::firmware::StrokeRecorder<1536, 10> g_recorder;

// A hand circling an ellipse (semi-axes a, b around (cx, cy)) with period T, sampled at 1 kHz
// through the recorder as TEACH does, for `seconds`.
void record_ellipse(double a, double b, double cx, double cy, double period_s, double seconds) {
  g_recorder.clear();
  const auto ticks = static_cast<int>(seconds * 1000.0);
  for (int k = 0; k < ticks; ++k) {
    const double angle = kTwoPi * 0.001 * k / period_s;
    WIPER_ASSERT(g_recorder.add(static_cast<float>(cx + a * std::cos(angle)),
                                static_cast<float>(cy + b * std::sin(angle))) == Status::ok);
  }
  g_recorder.finish();
}

// One turn of the same ellipse as the paper teaches it (§II): the hand still at the turn's start
// for `rest_s`, round once in `period_s`, still again at its start for `rest_s`.
void record_one_turn(double a, double b, double period_s, double rest_s) {
  g_recorder.clear();
  const auto ticks = static_cast<int>((2.0 * rest_s + period_s) * 1000.0);
  for (int k = 0; k < ticks; ++k) {
    const double into = std::fmin(std::fmax(0.001 * k - rest_s, 0.0), period_s);
    const double angle = kTwoPi * into / period_s;
    WIPER_ASSERT(g_recorder.add(static_cast<float>(a * std::cos(angle)),
                                static_cast<float>(b * std::sin(angle))) == Status::ok);
  }
  g_recorder.finish();
}

// LEARN on what the recorder holds, into a primitive marked so a refusal shows it untouched.
Status learn_recorded(Primitive& p, std::size_t kernels = 25) {
  p.period_s = 9.0f;
  return g_learner.learn(g_recorder.t(), g_recorder.x(), g_recorder.y(), kernels, p).status();
}

}  // namespace

TEST_GROUP(StrokeLearner){};

TEST(StrokeLearner, LearnsAnEllipsesPeriodShapeAndFootprint) {
  record_ellipse(0.12, 0.05, 0.3, -0.1, 1.3, 6.0);
  Primitive p;
  const wiper::Result<wiper::firmware::LearnReport> report =
      g_learner.learn(g_recorder.t(), g_recorder.x(), g_recorder.y(), 25, p);
  CHECK_EQUAL(Status::ok, report.status());
  DOUBLES_EQUAL(1.3, p.period_s, 0.013);  // within 1 %
  CHECK(report->period.cycles >= 3);
  CHECK(p.nrms < 0.01f);
  // The stroke is centred on the rhythm's mean (the extractor removes the drift), and every
  // point of it lies on the ellipse: x²/a² + y²/b² = 1.
  for (int k = 0; k < 40; ++k) {
    const float phase = static_cast<float>(k) / 40.0f;
    const double u = static_cast<double>(p.models[0].evaluate(phase)) / 0.12;
    const double v = static_cast<double>(p.models[1].evaluate(phase)) / 0.05;
    DOUBLES_EQUAL(1.0, std::sqrt(u * u + v * v), 0.03);
  }
  // The footprint is the ellipse's hull: its extent is the ellipse's box.
  float low_x = 1e9f;
  float high_x = -1e9f;
  float low_y = 1e9f;
  float high_y = -1e9f;
  for (const wiper::Point2<float>& v : p.hull) {
    low_x = std::fmin(low_x, v.x());
    high_x = std::fmax(high_x, v.x());
    low_y = std::fmin(low_y, v.y());
    high_y = std::fmax(high_y, v.y());
  }
  CHECK(p.hull.size() >= 6);
  DOUBLES_EQUAL(0.24, high_x - low_x, 0.01);
  DOUBLES_EQUAL(0.10, high_y - low_y, 0.01);
}

TEST(StrokeLearner, ARecordingWithoutARhythmIsRefusedAndNothingWritten) {
  g_recorder.clear();
  for (int k = 0; k < 5000; ++k) {
    WIPER_ASSERT(g_recorder.add(0.2f, 0.1f) == Status::ok);  // the hand rests
  }
  g_recorder.finish();
  Primitive p;
  CHECK_EQUAL(Status::constant_signal, learn_recorded(p));
  DOUBLES_EQUAL(9.0, p.period_s, 0.0);
  // Between one and 1.5 cycles.
  record_ellipse(0.1, 0.05, 0.0, 0.0, 2.0, 2.5);
  CHECK_EQUAL(Status::partial_cycle, learn_recorded(p));
  CHECK_EQUAL(Status::over_capacity, learn_recorded(p, 26));
}

// A hand going back and forth along one line (stroke_learn_fuzz's finding: a sliver of float
// rounding came out as a footprint the planner would tile): no area, refused, nothing written.
// The same motion opened into an ellipse 100 times thinner than long is an area, learnt.
TEST(StrokeLearner, AStrokeAlongALineIsRefusedAThinEllipseLearnt) {
  g_recorder.clear();
  for (int k = 0; k < 6000; ++k) {
    const double s = 0.15 * std::cos(kTwoPi * 0.001 * k / 1.2);
    WIPER_ASSERT(g_recorder.add(static_cast<float>(0.3 + 0.77 * s),
                                static_cast<float>(-0.1 + 0.64 * s)) == Status::ok);
  }
  g_recorder.finish();
  Primitive p;
  CHECK_EQUAL(Status::degenerate_input, learn_recorded(p));
  DOUBLES_EQUAL(9.0, p.period_s, 0.0);
  CHECK(p.hull.empty());

  record_ellipse(0.15, 0.0015, 0.3, -0.1, 1.2, 6.0);
  CHECK_EQUAL(Status::ok, learn_recorded(p));
  DOUBLES_EQUAL(1.2, p.period_s, 0.012);
}

TEST(StrokeLearner, OneDemonstratedTurnIsLearntAsThatPeriod) {
  // On the target, as the board learns it: 0.4 s still, one turn in 1.3 s, 0.4 s still.
  record_one_turn(0.12, 0.05, 1.3, 0.4);
  Primitive p;
  const wiper::Result<wiper::firmware::LearnReport> report =
      g_learner.learn(g_recorder.t(), g_recorder.x(), g_recorder.y(), 25, p);
  CHECK_EQUAL(Status::ok, report.status());
  CHECK(report->period.one_stroke);
  CHECK_EQUAL(1U, report->period.cycles);
  DOUBLES_EQUAL(1.3, p.period_s, 0.026);  // within 2 % (the rests trimmed on a 10 ms grid)
  for (int k = 0; k < 40; ++k) {          // on the ellipse, centred on the turn's mean
    const float phase = static_cast<float>(k) / 40.0f;
    const double u = static_cast<double>(p.models[0].evaluate(phase)) / 0.12;
    const double v = static_cast<double>(p.models[1].evaluate(phase)) / 0.05;
    DOUBLES_EQUAL(1.0, std::sqrt(u * u + v * v), 0.05);
  }
  // Half a turn does not come back: refused, the primitive untouched.
  g_recorder.clear();
  for (int k = 0; k < 1500; ++k) {
    const double angle = kTwoPi * 0.5 * std::fmin(0.001 * k, 0.65) / 0.65;
    WIPER_ASSERT(g_recorder.add(static_cast<float>(0.12 * std::cos(angle)),
                                static_cast<float>(0.05 * std::sin(angle))) == Status::ok);
  }
  g_recorder.finish();
  CHECK_EQUAL(Status::open_stroke, learn_recorded(p));
  DOUBLES_EQUAL(9.0f, p.period_s, 0.0f);
}
