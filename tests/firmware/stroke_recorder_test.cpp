#include "stroke_recorder.hpp"

#include <cmath>
#include <limits>

#include "unit_test.hpp"

namespace {

using Recorder = wiper::firmware::StrokeRecorder<8, 10>;

}  // namespace

TEST_GROUP(StrokeRecorder){};

TEST(StrokeRecorder, AveragesEachDecimationWindowAndStampsItsStart) {
  static Recorder recorder;
  recorder.clear();
  // x = tick index, y = −2 · tick index: the average of ticks 10k … 10k + 9 is 10k + 4.5.
  for (int tick = 0; tick < 35; ++tick) {
    CHECK_EQUAL(wiper::Status::ok,
                recorder.add(static_cast<float>(tick), -2.0f * static_cast<float>(tick)));
  }
  UNSIGNED_LONGS_EQUAL(3, recorder.size());  // the last 5 ticks are a partial window
  recorder.finish();
  for (std::size_t k = 0; k < 3; ++k) {
    DOUBLES_EQUAL(10.0 * static_cast<double>(k) + 4.5, recorder.x()[k], 1e-5);
    DOUBLES_EQUAL(-2.0 * (10.0 * static_cast<double>(k) + 4.5), recorder.y()[k], 1e-5);
    DOUBLES_EQUAL(0.01 * static_cast<double>(k), recorder.t()[k], 1e-7);
  }
  CHECK_EQUAL(wiper::Status::invalid_state, recorder.add(1.0f, 1.0f));
}

TEST(StrokeRecorder, KeepsTheNewestSamplesInTimeOrderWhenTheRingWraps) {
  static Recorder recorder;
  recorder.clear();
  for (int tick = 0; tick < 130; ++tick) {  // 13 averages into 8 places
    CHECK_EQUAL(wiper::Status::ok, recorder.add(static_cast<float>(tick), 0.0f));
  }
  recorder.finish();
  UNSIGNED_LONGS_EQUAL(8, recorder.x().size());
  for (std::size_t k = 0; k < 8; ++k) {
    DOUBLES_EQUAL(10.0 * static_cast<double>(k + 5) + 4.5, recorder.x()[k], 1e-4);
  }
}

TEST(StrokeRecorder, RefusesNonFiniteSamplesAndKeepsTheRest) {
  static Recorder recorder;
  recorder.clear();
  for (int tick = 0; tick < 10; ++tick) {
    CHECK_EQUAL(wiper::Status::non_finite_input,
                recorder.add(std::numeric_limits<float>::quiet_NaN(), 0.0f));
    CHECK_EQUAL(wiper::Status::non_finite_input,
                recorder.add(0.0f, std::numeric_limits<float>::infinity()));
    CHECK_EQUAL(wiper::Status::ok, recorder.add(1.0f, 2.0f));
  }
  recorder.finish();
  UNSIGNED_LONGS_EQUAL(1, recorder.size());
  DOUBLES_EQUAL(1.0, recorder.x()[0], 1e-7);
  DOUBLES_EQUAL(2.0, recorder.y()[0], 1e-7);
}
