#include "algo/core/status.hpp"

namespace wiper {

const char* to_string(Status status) {
  switch (status) {
    case Status::ok:
      return "ok";
    case Status::non_finite_input:
      return "non_finite_input";
    case Status::empty_input:
      return "empty_input";
    case Status::out_of_range:
      return "out_of_range";
    case Status::over_capacity:
      return "over_capacity";
    case Status::degenerate_input:
      return "degenerate_input";
    case Status::invalid_state:
      return "invalid_state";
    case Status::timeout:
      return "timeout";
    case Status::too_few_samples:
      return "too_few_samples";
    case Status::too_few_cycles:
      return "too_few_cycles";
    case Status::constant_signal:
      return "constant_signal";
    case Status::non_increasing_time:
      return "non_increasing_time";
    case Status::too_few_vertices:
      return "too_few_vertices";
    case Status::self_intersecting:
      return "self_intersecting";
    case Status::zero_area:
      return "zero_area";
    case Status::outside_region:
      return "outside_region";
    case Status::unreachable:
      return "unreachable";
    case Status::keep_out_contact:
      return "keep_out_contact";
    case Status::no_record:
      return "no_record";
    case Status::incompatible_version:
      return "incompatible_version";
    case Status::malformed_input:
      return "malformed_input";
    case Status::bad_encoding:
      return "bad_encoding";
    case Status::corrupt_record:
      return "corrupt_record";
    case Status::not_erased:
      return "not_erased";
  }
  return "unknown_status";
}

}  // namespace wiper
