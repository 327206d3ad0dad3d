#include "algo/core/status.hpp"

#include "algo/core/enum_names.hpp"

namespace wiper {
namespace {

constexpr std::array<const char*, 26> kNames{"ok",
                                             "non_finite_input",
                                             "empty_input",
                                             "out_of_range",
                                             "over_capacity",
                                             "degenerate_input",
                                             "invalid_state",
                                             "timeout",
                                             "too_few_samples",
                                             "too_few_cycles",
                                             "constant_signal",
                                             "non_increasing_time",
                                             "too_few_vertices",
                                             "self_intersecting",
                                             "zero_area",
                                             "outside_region",
                                             "unreachable",
                                             "keep_out_contact",
                                             "no_record",
                                             "incompatible_version",
                                             "malformed_input",
                                             "bad_encoding",
                                             "corrupt_record",
                                             "not_erased",
                                             "open_stroke",
                                             "partial_cycle"};
static_assert(kNames.size() == static_cast<std::size_t>(Status::partial_cycle) + 1,
              "a name for every Status, in declaration order");

}  // namespace

const char* to_string(Status status) {
  return enum_name(status, kNames, "unknown_status");
}

}  // namespace wiper
