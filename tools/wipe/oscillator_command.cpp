#include "oscillator_command.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "algo/primitives/ijspeert_oscillator.hpp"
#include "algo/primitives/phase_oscillator.hpp"
#include "command_line.hpp"
#include "output_file.hpp"

namespace wiper::tools {
namespace {

constexpr double kDt = 0.001;

IjspeertOscillator<double> ijspeert(double period_s, double z0, double u0) {
  IjspeertParameters<double> p;
  p.frequency = 2.0 * 3.14159265358979323846 / period_s;
  p.dt = kDt;
  Result<IjspeertOscillator<double>> made = IjspeertOscillator<double>::create(p, z0, u0);
  if (!made.ok()) {
    throw InputError(std::string("the oscillator: ") + to_string(made.status()));
  }
  return made.value();
}

}  // namespace

int run_oscillator(const std::vector<std::string>& arguments) {
  const CommandLine options(arguments, {"out", "period", "stop"});
  const std::filesystem::path out = options.required_text("out");
  const double period_s = options.number("period", 1.0, 0.05, 100.0);
  // By default the stop comes where u is far from 0: at u = 0 with E = E₀, Eq. (1) rests too.
  double stop_from = 2.2 * period_s;
  double stop_to = 3.2 * period_s;
  if (options.has("stop")) {
    const std::string text = *options.text("stop");
    if (std::sscanf(text.c_str(), "%lf,%lf", &stop_from, &stop_to) != 2 ||
        !std::isfinite(stop_from) || !std::isfinite(stop_to) || !(stop_from >= 0.0) ||
        !(stop_to > stop_from) || stop_to > 1000.0) {
      throw UsageError("--stop needs T0,T1 in seconds, 0 <= T0 < T1 <= 1000, got '" + text + "'");
    }
  }
  if (!std::filesystem::is_directory(out)) {
    throw InputError("'" + out.string() + "' is not a directory");
  }

  // Fig. 1: from inside (a small push off the origin) and from outside the limit cycle.
  const double k = 2.0 * 3.14159265358979323846 / period_s;
  const double radius = std::sqrt(2.0 * IjspeertParameters<double>{}.target_energy);  // in z
  std::ostringstream limit;
  limit << "run,t,u,z,energy,phase\n";
  const struct {
    const char* name;
    double z0;
    double u0;
  } starts[] = {{"inside", 0.05 * radius, 0.0}, {"outside", 1.8 * radius, 1.2 * radius / k}};
  for (const auto& start : starts) {
    IjspeertOscillator<double> o = ijspeert(period_s, start.z0, start.u0);
    for (long n = 0; n <= static_cast<long>(std::lround(4.0 * period_s / kDt)); ++n) {
      char row[160];
      std::snprintf(row, sizeof row, "%s,%.3f,%.6f,%.6f,%.6f,%.5f\n", start.name,
                    static_cast<double>(n) * kDt, o.u(), o.z(), o.energy(), o.phase());
      limit << row;
      (void)o.step(0.0);
    }
  }

  // Fig. 2: both oscillators on the limit cycle, a full stop signal from T0 to T1.
  IjspeertOscillator<double> reference = ijspeert(period_s, radius, 0.0);
  PhaseOscillatorParameters<double> sawtooth_parameters;
  sawtooth_parameters.step = kDt / period_s;
  Result<PhaseOscillator<double>> sawtooth_made =
      PhaseOscillator<double>::create(sawtooth_parameters, reference.phase());
  if (!sawtooth_made.ok()) {
    throw InputError(std::string("the phase oscillator: ") + to_string(sawtooth_made.status()));
  }
  PhaseOscillator<double> sawtooth = sawtooth_made.value();
  std::ostringstream braking;
  braking << "t,stop,phase_ijspeert,phase_sawtooth,u,z\n";
  const double end_s = stop_to + 2.0 * period_s;
  double ijspeert_advance_in_stop = 0.0;
  double sawtooth_advance_in_stop = 0.0;
  for (long n = 0; n <= static_cast<long>(std::lround(end_s / kDt)); ++n) {
    const double t = static_cast<double>(n) * kDt;
    const bool stop = t >= stop_from && t < stop_to;
    char row[160];
    std::snprintf(row, sizeof row, "%.3f,%d,%.5f,%.5f,%.6f,%.6f\n", t, stop ? 1 : 0,
                  reference.phase(), sawtooth.phase(), reference.u(), reference.z());
    braking << row;
    const double error = stop ? std::numeric_limits<double>::infinity() : 0.0;
    const double before_ijspeert = reference.phase();
    const double before_sawtooth = sawtooth.phase();
    (void)reference.step(error);
    (void)sawtooth.step(error);
    if (stop) {
      // Phase advance in turns, across a wrap too.
      ijspeert_advance_in_stop += std::fmod(reference.phase() - before_ijspeert + 1.5, 1.0) - 0.5;
      sawtooth_advance_in_stop += std::fmod(sawtooth.phase() - before_sawtooth + 1.5, 1.0) - 0.5;
    }
  }
  write_atomically((out / "limit_cycle.csv").string(), limit.str());
  write_atomically((out / "braking.csv").string(), braking.str());
  const nlohmann::json summary = {{"period_s", period_s},
                                  {"stop", {stop_from, stop_to}},
                                  {"phase_advance_in_stop_ijspeert", ijspeert_advance_in_stop},
                                  {"phase_advance_in_stop_sawtooth", sawtooth_advance_in_stop},
                                  {"out", out.string()}};
  std::cout << summary.dump() << '\n';
  return 0;
}

}  // namespace wiper::tools
