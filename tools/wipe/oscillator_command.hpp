#pragma once

#include <string>
#include <vector>

namespace wiper::tools {

/// `wipe oscillator --out DIR [--period S] [--stop T0,T1]`: the two oscillators of the paper's
/// §II, for its Figs. 1 and 2. DIR/limit_cycle.csv (run,t,u,z,energy,phase): Ijspeert's
/// oscillator (Eqs. (1)-(3)) from a start inside and one outside its limit cycle.
/// DIR/braking.csv (t,stop,phase_ijspeert,phase_sawtooth,u,z): both oscillators through a
/// full stop signal (e = +inf) from T0 to T1 (default 2.2 and 3.2 periods), Eq. (2)'s and
/// Eq. (4)'s braking. Prints one JSON
/// line. Throws UsageError or InputError; no file is written on error.
int run_oscillator(const std::vector<std::string>& arguments);

}  // namespace wiper::tools
