#pragma once

#include <cstdint>

namespace wiper {

/// Why an operation did not happen. Every function that takes outside data returns one of these
/// (or a Result carrying one) and leaves its state unchanged when it is not `ok`.
enum class [[nodiscard]] Status : std::uint8_t{
    ok = 0,
    non_finite_input,      ///< a NaN or an infinity where a finite number is needed
    empty_input,           ///< no data where some is needed
    out_of_range,          ///< a value outside its documented range
    over_capacity,         ///< more data than the static capacity chosen at compile time
    degenerate_input,      ///< finite and in range, but geometrically or numerically degenerate
    invalid_state,         ///< the call is not allowed in the object's current state
    timeout,               ///< something did not happen in time
    too_few_samples,       ///< fewer samples than the method needs
    too_few_cycles,        ///< a rhythmic recording repeats, but no period is found in it
    constant_signal,       ///< a recording that does not move
    non_increasing_time,   ///< time stamps that do not strictly increase
    too_few_vertices,      ///< a polygon with fewer than 3 vertices
    self_intersecting,     ///< a polygon whose edges cross or touch (other than neighbours at their
                           ///< shared vertex)
    zero_area,             ///< a polygon (or raster) that encloses nothing
    outside_region,        ///< something that must lie in the region (a keep-out) does not touch it
    unreachable,           ///< no route joins two places (keep-outs cut the table apart), or a
                           ///< pose is beyond the arm's reach
    keep_out_contact,      ///< a copy or a transition would touch a keep-out
    no_record,             ///< storage holds no valid record of the kind asked for
    incompatible_version,  ///< a stored record written in another format version
    malformed_input,       ///< text that does not parse: not a number, a point, a known word
    bad_encoding,          ///< bytes whose framing is broken (COBS: a zero, a code past the end)
    corrupt_record,        ///< a stored payload whose lengths and counts disagree
    not_erased,            ///< flash that would need a cleared bit set, or a unit programmed
                           ///< twice between erases
    open_stroke,           ///< a demonstration of one stroke whose end is not near its start
    partial_cycle,         ///< a demonstration of more than one period but under 1.5: neither
                           ///< one stroke nor enough cycles to average
};

/// A stable, human-readable name (the enumerator's name), for logs and the console.
const char* to_string(Status status);

inline constexpr bool is_ok(Status status) {
  return status == Status::ok;
}

}  // namespace wiper

/// Returns the status from the enclosing function if `expression` is not ok.
#define WIPER_TRY(expression)                               \
  do {                                                      \
    const ::wiper::Status wiper_try_status_ = (expression); \
    if (wiper_try_status_ != ::wiper::Status::ok) {         \
      return wiper_try_status_;                             \
    }                                                       \
  } while (false)
