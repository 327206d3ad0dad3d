#pragma once

#include <string>
#include <vector>

namespace wiper::tools {

/// `wipe plan --region REGION.json --primitive primitive.json [--raster N] [--seed S]
/// [--budget-ms T] [--start X,Y] [--out plan.json] …`: covers the region with copies of the
/// learnt stroke, orders them and writes plan.json; one JSON summary line on stdout.
int run_plan(const std::vector<std::string>& arguments);

}  // namespace wiper::tools
