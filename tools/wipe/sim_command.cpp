#include "sim_command.hpp"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "algo/control/control_loop.hpp"
#include "algo/control/lwr4_cell.hpp"
#include "arm_reach.hpp"
#include "command_line.hpp"
#include "csv_table.hpp"
#include "force_figures.hpp"
#include "host_capacities.hpp"
#include "json_input.hpp"
#include "learn_command.hpp"
#include "output_file.hpp"
#include "plan_command.hpp"
#include "sim/bench_person.hpp"
#include "sim/lwr4_arm.hpp"
#include "sim/simulated_cell.hpp"
#include "stroke_models.hpp"
#include "swept_coverage.hpp"

namespace wiper::tools {
namespace {

// The board's control loop at the host's capacities, in double.
using Loop = ControlLoop<double, kMaxKernels, kMaxCopies, kMaxVia>;
using Controller = Loop::Controller;
using Cell = sim::SimulatedCell<Loop>;
using LwrCell = Lwr4Cell<double>;
using Arm = sim::SimulatedArm;
using Vector = Arm::Vector;
using V3 = Eigen::Vector3d;
using Models = Controller::Executor::Generator::Models;

constexpr double kDt = 0.001;

void check(Status status, const std::string& what) {
  if (status != Status::ok) {
    throw InputError(what + " (" + std::string(to_string(status)) + ")");
  }
}

struct Push {
  bool given = false;
  double t0 = 0.0;
  double t1 = 0.0;
  double dx = 0.0;
  double dy = 0.0;
};

Push parse_push(const std::string& text) {
  Push push;
  push.given = true;
  char c1 = 0;
  char c2 = 0;
  char c3 = 0;
  std::istringstream in(text);
  if (!(in >> push.t0 >> c1 >> push.t1 >> c2 >> push.dx >> c3 >> push.dy) || c1 != ',' ||
      c2 != ',' || c3 != ',' || !in.eof() || !std::isfinite(push.t0) || !std::isfinite(push.t1) ||
      !std::isfinite(push.dx) || !std::isfinite(push.dy) || push.t0 < 0.0 || !(push.t1 > push.t0)) {
    throw UsageError("--push needs T0,T1,DX,DY (seconds, 0 <= T0 < T1, metres), got '" + text +
                     "'");
  }
  return push;
}

struct Primitive {
  Models models;
  double period_s = 0.0;
  Point2<double> anchor;
};

Primitive load_primitive(const std::string& path) {
  const nlohmann::json json = read_json(path);
  if (!json.contains("parameters") || !json["parameters"].contains("x") ||
      !json["parameters"].contains("y") || !json.contains("period_s") ||
      !json["period_s"].is_number() || !json.contains("model") || !json["model"].is_array() ||
      json["model"].empty()) {
    throw InputError("'" + path + "' is not a primitive (write it with wipe learn)");
  }
  Primitive p;
  p.models = stroke_models_from(json, path);
  p.period_s = json["period_s"].get<double>();
  if (!(p.period_s > 0.01) || !(p.period_s < 60.0)) {
    throw InputError("'" + path + "': period_s must be within (0.01, 60) s");
  }
  p.anchor = Point2<double>(p.models[0].evaluate(0.0), p.models[1].evaluate(0.0));
  return p;
}

struct LoadedPlan {
  std::vector<ExecutionCopy<double>> copies;
  std::vector<Point2<double>> via;
  nlohmann::json region;
  double cell_m = 0.0;
  double keep_out_clearance_m = 0.0;  ///< the band round a keep-out neither required nor judged
  double tool_radius_m = 0.0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> outline;  ///< the table's corners (or the copies' anchors)
  /// What the arm must reach, as the board checks a plan: every waypoint and every copy's
  /// footprint vertex.
  std::vector<Eigen::Vector2d> path;
  std::optional<Eigen::Vector3d> arm_origin;  ///< the table origin `wipe plan --arm` planned at
  std::optional<Eigen::Vector3d> arm_normal;  ///< and its normal (absent before inclined tables)
  ExecutionEnd<double> end;                   ///< `wipe plan --end`: where the tool goes last
  std::optional<Eigen::Vector2d> start;       ///< `wipe plan --start`: where the tool starts
};

// A placement's entry (plan.json "entry_phase", "reversed"; absent in plans before them: the
// anchor, forward).
void read_entry(const nlohmann::json& p, const std::string& path, ExecutionCopy<double>& copy) {
  if (p.contains("entry_phase")) {
    if (!p["entry_phase"].is_number() || !(p["entry_phase"].get<double>() >= 0.0) ||
        !(p["entry_phase"].get<double>() < 1.0)) {
      throw InputError("'" + path + "': entry_phase must be a number in [0, 1)");
    }
    copy.entry_phase = p["entry_phase"].get<double>();
  }
  if (p.contains("reversed")) {
    if (!p["reversed"].is_boolean()) {
      throw InputError("'" + path + "': reversed must be true or false");
    }
    copy.reversed = p["reversed"].get<bool>();
  }
}

LoadedPlan load_plan(const std::string& path) {
  const nlohmann::json json = read_json(path);
  if (!json.contains("placements") || !json["placements"].is_array() || !json.contains("region") ||
      !json.contains("raster")) {
    throw InputError("'" + path + "' is not a plan (write it with wipe plan)");
  }
  LoadedPlan plan;
  plan.region = json["region"];
  if (json.contains("arm") && json["arm"].is_object() && json["arm"].contains("table_origin")) {
    const nlohmann::json& o = json["arm"]["table_origin"];
    if (!o.is_array() || o.size() != 3 || !o[0].is_number() || !o[1].is_number() ||
        !o[2].is_number()) {
      throw InputError("'" + path + "': arm.table_origin must be [x, y, z]");
    }
    plan.arm_origin = Eigen::Vector3d(o[0].get<double>(), o[1].get<double>(), o[2].get<double>());
    if (json["arm"].contains("table_normal")) {
      const nlohmann::json& n = json["arm"]["table_normal"];
      if (!n.is_array() || n.size() != 3 || !n[0].is_number() || !n[1].is_number() ||
          !n[2].is_number() ||
          !(Eigen::Vector3d(n[0].get<double>(), n[1].get<double>(), n[2].get<double>()).norm() >
            1e-9)) {
        throw InputError("'" + path + "': arm.table_normal must be [nx, ny, nz], not zero");
      }
      plan.arm_normal =
          Eigen::Vector3d(n[0].get<double>(), n[1].get<double>(), n[2].get<double>()).normalized();
    }
  }
  plan.cell_m = json["raster"].value("cell_m", 0.0);
  plan.keep_out_clearance_m = json.value("keep_out_clearance_m", 0.0);
  if (!(plan.keep_out_clearance_m >= 0.0) || !(plan.keep_out_clearance_m <= 1.0)) {
    throw InputError("'" + path + "': keep_out_clearance_m must be within [0, 1] m");
  }
  plan.tool_radius_m = json.value("tool_radius_m", 0.0);
  if (json["placements"].empty() || json["placements"].size() > kMaxCopies) {
    throw InputError("'" + path + "': 1 to " + std::to_string(kMaxCopies) + " placements expected");
  }
  for (const nlohmann::json& p : json["placements"]) {
    ExecutionCopy<double> copy;
    copy.anchor = Point2<double>(p.at("x").get<double>(), p.at("y").get<double>());
    copy.rotation_rad = p.at("theta").get<double>();
    copy.scale = p.at("scale").get<double>();
    copy.first_via = static_cast<std::uint16_t>(plan.via.size());
    for (const Point2<float>& v : points_from_json(p.at("via"), "via")) {
      plan.via.push_back(v.cast<double>());
    }
    if (plan.via.size() > kMaxVia) {
      throw InputError("'" + path + "': more than " + std::to_string(kMaxVia) + " waypoints");
    }
    copy.via_count = static_cast<std::uint16_t>(plan.via.size() - copy.first_via);
    read_entry(p, path, copy);
    plan.copies.push_back(copy);
    for (std::size_t i = copy.first_via; i < plan.via.size(); ++i) {
      plan.path.push_back(plan.via[i]);
    }
    if (p.contains("hull")) {
      for (const Point2<float>& v : points_from_json(p.at("hull"), "hull")) {
        plan.path.push_back(v.cast<double>());
      }
    }
  }
  if (json.contains("start") && !json["start"].is_null()) {
    plan.start =
        points_from_json(nlohmann::json::array({json["start"]}), "start")[0].cast<double>();
  }
  if (json.contains("end") && !json["end"].is_null()) {
    const std::vector<Point2<float>> end =
        points_from_json(nlohmann::json::array({json["end"]}), "end");
    plan.end.enabled = true;
    plan.end.point = end[0].cast<double>();
    plan.end.first_via = static_cast<std::uint16_t>(plan.via.size());
    if (json.contains("end_via")) {
      for (const Point2<float>& v : points_from_json(json["end_via"], "end_via")) {
        plan.via.push_back(v.cast<double>());
        plan.path.push_back(plan.via.back());
      }
    }
    if (plan.via.size() > kMaxVia) {
      throw InputError("'" + path + "': more than " + std::to_string(kMaxVia) + " waypoints");
    }
    plan.end.via_count = static_cast<std::uint16_t>(plan.via.size() - plan.end.first_via);
    plan.path.push_back(plan.end.point);
  }
  // The region's middle: it goes to the arm's working centre.
  const nlohmann::json outline =
      plan.region.contains("outline") ? plan.region["outline"] : nlohmann::json::array();
  std::vector<Point2<float>> points =
      outline.empty() ? std::vector<Point2<float>>{} : points_from_json(outline, "outline");
  if (points.empty()) {
    for (const auto& c : plan.copies) {
      points.push_back(c.anchor.cast<float>());
    }
  }
  Eigen::Vector2d low = points[0].cast<double>();
  Eigen::Vector2d high = low;
  for (const Point2<float>& p : points) {
    low = low.cwiseMin(p.cast<double>());
    high = high.cwiseMax(p.cast<double>());
  }
  plan.centre = 0.5 * (low + high);
  for (const Point2<float>& p : points) {
    plan.outline.push_back(p.cast<double>());
  }
  return plan;
}

// The cell's arm, its table and where the tool starts: over plane point `over`, normal to it.
struct Setup {
  Arm::Dynamics dynamics;
  TableFrame<double> table;
  Vector start;
};

Setup make_setup(const V3& table_origin, const V3& table_normal, const Eigen::Vector2d& over,
                 const std::vector<Eigen::Vector2d>& must_reach, bool as_the_board = false) {
  const Result<Arm::Dynamics> dynamics = LwrCell::dynamics();
  check(dynamics.status(), "the arm model");
  const Result<TableFrame<double>> table = LwrCell::table_at(table_origin, table_normal);
  check(table.status(), "the table frame");
  const Result<Vector> start =
      LwrCell::tool_normal(*dynamics, *table, over.x(), over.y(), LwrCell::kStartHeightM);
  if (!start.ok()) {
    throw InputError(
        "the table is beyond the arm's reach (give --table-origin, or another --table-normal)");
  }
  // Every point the arm must follow: as the board checks a plan (ArmReach: the pose, the joint
  // margins, the conditioning) for a plan made for the arm; else reachable at all by inverse
  // kinematics with the tool normal to the table.
  const ArmReach reach(table_origin, table_normal);
  const InverseKinematics<double, 7> ik = LwrCell::inverse_kinematics();
  const Eigen::Matrix3d seed_rotation = dynamics->chain().forward(*start).topLeftCorner<3, 3>();
  for (const Eigen::Vector2d& p : must_reach) {
    Vector q;
    const bool reached =
        as_the_board ? reach.at(p.cast<float>()) == Status::ok
                     : ik.solve(dynamics->chain(), table->to_world(p.x(), p.y()),
                                table->tool_rotation_near(seed_rotation), *start, q) == Status::ok;
    if (!reached) {
      throw InputError("the table point " + ArmReach::where(p.x(), p.y()) +
                       " is beyond the LWR4's reach with the tool normal to the table (on a "
                       "horizontal table a band about 0.35 m deep in front of the arm; give "
                       "--table-origin, a smaller region, or plan with wipe plan --arm lwr4)");
    }
  }
  return {dynamics.value(), table.value(), start.value()};
}

std::unique_ptr<Cell> make_cell(const Setup& setup, double force_n) {
  const Result<Arm> arm = sim::simulated_lwr4(setup.table, &setup.start);
  check(arm.status(), "the simulated arm");
  auto cell = std::make_unique<Cell>(arm.value());
  ImpedanceParameters<double> parameters;
  parameters.execute.normal_force_n = force_n;
  check(cell->configure(setup.dynamics, setup.table, parameters), "the controller");
  check(cell->power_up(), "the bus did not come up");
  return cell;
}

// One tick of the board's loop; the law must run (the link stays ACTIVE on the bench).
const Controller::Tick& tick(Cell& cell, const V3& hand_force = V3::Zero(),
                             LoopRequest request = LoopRequest::none,
                             const Loop::Plan* plan = nullptr,
                             const std::string& refused = "the control loop refused a request",
                             std::size_t first_copy = 0) {
  const Loop::Tick& t = cell.tick(hand_force, request, plan, first_copy);
  check(t.request, refused);
  if (!t.law_ran) {
    throw InputError(t.law_failed ? "the control law refused a state (the loop faulted)"
                                  : "the bus left ACTIVE");
  }
  return t.law;
}

// Lets the arm settle in HOLD after the brakes open: `ticks` of the law, the first of which
// was power_up()'s last.
void settle(Cell& cell, int ticks) {
  for (int k = 1; k < ticks; ++k) {
    tick(cell);
  }
}

void progress(bool terminal, double t, const std::string& what) {
  if (terminal && std::fmod(t, 0.5) < kDt) {
    std::fprintf(stderr, "\rwipe sim: %6.1f s  %s   ", t, what.c_str());
  }
}

int run_teach(const CommandLine& options, bool terminal) {
  const std::string demo = options.required_text("teach");
  const std::string out_primitive = options.required_text("out-primitive");
  const auto kernels =
      static_cast<std::size_t>(options.integer("kernels", 25, 1, static_cast<long>(kMaxKernels)));
  const CsvTable table(demo);
  const Result<sim::Demonstration> demonstration =
      sim::Demonstration::create(table.column("t"), table.column("x"), table.column("y"));
  switch (demonstration.status()) {
    case Status::ok:
      break;
    case Status::too_few_samples:
      throw InputError("'" + demo + "': fewer than 2 samples");
    case Status::non_increasing_time:
      throw InputError("'" + demo + "': time stamps do not strictly increase");
    case Status::non_finite_input:
      throw InputError("'" + demo + "': a NaN or infinite value");
    default:
      throw InputError("'" + demo + "': not a demonstration (" +
                       std::string(to_string(demonstration.status())) + ")");
  }
  // The demonstration's middle goes to the cell's table origin; the recording is shifted back,
  // so the primitive is in the demonstration's coordinates, as `wipe learn` writes it.
  const Eigen::Vector2d centre = demonstration->centre();
  Eigen::Vector2d low = demonstration->path_m.front();
  Eigen::Vector2d high = low;
  for (const Eigen::Vector2d& p : demonstration->path_m) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const V3 normal = options.has("table-normal")
                        ? ArmReach::parse_normal(*options.text("table-normal"), "table-normal")
                        : V3::UnitZ();
  const V3 origin = options.has("table-origin")
                        ? ArmReach::parse_origin(*options.text("table-origin"), "table-origin")
                        : ArmReach::centring(centre, normal);
  const Setup setup =
      make_setup(origin, normal, centre, {low, high, {low.x(), high.y()}, {high.x(), low.y()}});
  auto cell = make_cell(setup, 0.0);
  settle(*cell, 500);
  // The person guides the tool from where it hovers through the demonstration; TEACH starts
  // with the first tick.
  sim::BenchPerson person(setup.table, kDt);
  const double duration = person.guide(*demonstration, 0.0, cell->arm().tool_position());
  std::vector<double> rt;
  std::vector<double> rx;
  std::vector<double> ry;
  double error_sum = 0.0;
  const auto steps = static_cast<long>(std::llround(duration / kDt));
  constexpr double kApproach = sim::BenchPerson::kApproachS;
  for (long k = 0; k <= steps; ++k) {
    const double time = static_cast<double>(k) * kDt;
    const Controller::Tick& s = tick(*cell, person.force(time, cell->arm()),
                                     k == 0 ? LoopRequest::teach : LoopRequest::none);
    if (time >= kApproach) {
      // The board records what it measures: the tool point in the plane.
      rt.push_back(time - kApproach);
      rx.push_back(s.tool_plane.x() + centre.x());
      ry.push_back(s.tool_plane.y() + centre.y());
      const Eigen::Vector2d wanted = demonstration->at(time - kApproach);
      error_sum += (Eigen::Vector2d(rx.back(), ry.back()) - wanted).squaredNorm();
    }
    progress(terminal, time, "teaching");
  }
  if (terminal) {
    std::fprintf(stderr, "\r%60s\r", "");
  }
  nlohmann::json primitive = learn_primitive(rt, rx, ry, kernels, demo);
  primitive["taught_on"] = "wipe sim (simulated LWR4, TEACH mode, recorded at 1 kHz)";
  write_atomically(out_primitive, primitive.dump(1));
  nlohmann::json summary = learn_summary(primitive, out_primitive);
  summary["teach_rms_error_m"] = std::sqrt(error_sum / static_cast<double>(rt.size()));
  summary["samples_recorded"] = rt.size();
  std::cout << summary.dump() << '\n';
  return 0;
}

// One row of log.csv (1 kHz): what the law did this tick and the arm's joints.
void log_row(std::ostringstream& log, double time, const Controller::Tick& s, double contact,
             const Vector& q, int pass) {
  const ImpedanceOutput<double, 7>& law = s.impedance;
  const unsigned limits =
      (law.position_error_clipped ? 1u : 0u) | (law.orientation_error_clipped ? 2u : 0u) |
      (law.joint_limit_active ? 4u : 0u) | (law.normal_guard_active ? 8u : 0u) |
      (law.limits.magnitude_limited ? 16u : 0u) | (law.limits.rate_limited ? 32u : 0u);
  char row[320];
  std::snprintf(row, sizeof row,
                "%.3f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%u,%.3f,%d,%.5f,%.3f,%u,"
                "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%d\n",
                time, s.desired.x(), s.desired.y(), s.tool_plane.x(), s.tool_plane.y(), s.phase,
                s.braking, static_cast<unsigned>(s.placement), contact,
                static_cast<int>(s.execution), s.tool_plane.z(), law.normal_force_n, limits, q(0),
                q(1), q(2), q(3), q(4), q(5), q(6), law.estimated_normal_force_n, pass);
  log << row;
}

// std::cout into a string while it lives (wipe plan's summary line, run inside wipe sim).
class CapturedOutput {
 public:
  CapturedOutput() : previous_(std::cout.rdbuf(text_.rdbuf())) {}
  ~CapturedOutput() { std::cout.rdbuf(previous_); }
  CapturedOutput(const CapturedOutput&) = delete;
  CapturedOutput& operator=(const CapturedOutput&) = delete;
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
  std::streambuf* previous_;
};

// The re-wipe (issue 18): what the wipe missed (the swept map) planned as wipe plan plans it,
// on the same region with the rest marked wiped (--wiped), from where the tool is, then
// executed by `execute` (returns when it was done, -1 if not). Returns the re-wipe's figures.
template <typename Execute>
nlohmann::json plan_and_run_rewipe(const CommandLine& options, const std::string& plan_path,
                                   const std::string& primitive_path, const SweptCoverage& swept,
                                   const Eigen::Vector2d& tool_at, Execute&& execute) {
  nlohmann::json out = {{"rewipe_copies", 0},
                        {"rewipe_completed", true},
                        {"rewipe_duration_s", 0.0},
                        {"rewipe_plan", nullptr}};
  if (!(swept.missed_area_m2() > 0.0)) {
    return out;  // nothing missed: nothing to re-wipe
  }
  const nlohmann::json first = read_json(plan_path);
  std::string directory_template =
      (std::filesystem::temp_directory_path() / "wipe-rewipe-XXXXXX").string();
  if (mkdtemp(directory_template.data()) == nullptr) {
    throw InputError("cannot make a directory for the re-wipe's plan");
  }
  const std::filesystem::path directory(directory_template);
  struct Cleanup {
    std::filesystem::path path;
    ~Cleanup() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  } cleanup{directory};
  const std::string region = (directory / "region.json").string();
  const std::string wiped = (directory / "wiped.json").string();
  const std::string plan = (directory / "plan.json").string();
  write_atomically(region, first.at("region").dump());
  write_atomically(wiped, swept.map().dump());
  const std::string model =
      options.text("rewipe-footprint").value_or(first.value("footprint_model", "hull"));
  std::vector<std::string> arguments = {
      "--region", region, "--primitive", primitive_path, "--wiped", wiped, "--out", plan,
      "--footprint", model, "--seed", std::to_string(first.value("seed", 1)), "--start",
      std::to_string(tool_at.x()) + "," + std::to_string(tool_at.y()),
      // The search ends on its own target, not on the wall clock: the same run on a busy
      // machine re-wipes the same plan.
      "--budget-ms", "0"};
  if (const double radius = first.value("tool_radius_m", 0.0); radius > 0.0) {
    arguments.insert(arguments.end(), {"--tool-radius", std::to_string(radius)});
  }
  if (first.contains("arm") && first["arm"].is_object() && first["arm"].contains("table_origin")) {
    const nlohmann::json& o = first["arm"]["table_origin"];
    arguments.insert(arguments.end(), {"--arm", "lwr4", "--table-origin",
                                       o[0].dump() + "," + o[1].dump() + "," + o[2].dump()});
    if (first["arm"].contains("table_normal")) {
      const nlohmann::json& n = first["arm"]["table_normal"];
      arguments.insert(arguments.end(),
                       {"--table-normal", n[0].dump() + "," + n[1].dump() + "," + n[2].dump()});
    }
  }
  nlohmann::json planned;
  {
    const CapturedOutput captured;
    if (run_plan(arguments) != 0) {
      throw InputError("the re-wipe could not be planned");
    }
    planned = nlohmann::json::parse(captured.text().substr(0, captured.text().find('\n')));
  }
  const LoadedPlan again = load_plan(plan);
  const double done_at = execute(again, plan);
  const nlohmann::json written = read_json(plan);
  out["rewipe_copies"] = again.copies.size();
  out["rewipe_cells_to_wipe"] = written.at("rewipe").at("cells_to_wipe");
  out["rewipe_completed"] = done_at >= 0.0;
  out["rewipe_plan"] = planned;
  return out;
}

int run_wipe(const CommandLine& options, bool terminal) {
  const std::string primitive_path = options.required_text("primitive");
  const std::string plan_path = options.required_text("plan");
  const Push push = options.has("push") ? parse_push(*options.text("push")) : Push{};
  const double force_n = options.number("force", 10.0, 0.0, 50.0);
  const Primitive primitive = load_primitive(primitive_path);
  const LoadedPlan plan = load_plan(plan_path);
  // A resume (the board's `resume`): the copies before it were wiped by an earlier run.
  const auto first_copy = static_cast<std::size_t>(
      options.integer("resume-from", 0, 0, static_cast<long>(plan.copies.size()) - 1));
  // Not judged beside a keep-out: the plan's clearance, at least a raster cell (by centre).
  const double band = std::fmax(plan.cell_m > 0.0 ? plan.cell_m : 0.01, plan.keep_out_clearance_m);
  const double resolution = options.number("resolution", 0.002, 0.0005, 0.05);
  // What the tool really wiped (its contact disc along the measured path, wherever it pressed
  // with at least a fifth of the set-point) and the paper's model of it (each stroke's hull).
  SweptCoverage swept(plan.region, band, resolution);
  SweptCoverage hull(plan.region, band, resolution);
  const double tool_radius = options.number(
      "tool-radius",
      plan.tool_radius_m > 0.0 ? plan.tool_radius_m : SweptCoverage::kDefaultToolRadiusM, 0.0, 0.5);

  // The table where it was planned for the arm (wipe plan --arm), else centred in its band.
  const V3 normal = options.has("table-normal")
                        ? ArmReach::parse_normal(*options.text("table-normal"), "table-normal")
                        : plan.arm_normal.value_or(V3::UnitZ());
  const V3 origin = options.has("table-origin")
                        ? ArmReach::parse_origin(*options.text("table-origin"), "table-origin")
                        : plan.arm_origin.value_or(ArmReach::centring(plan.centre, normal));
  // A plan made for the arm: its whole path, as the board checks it (what wipe plan --arm
  // accepted, this accepts). A plan made without: the table's corners.
  const bool for_the_arm = plan.arm_origin.has_value() && !plan.path.empty();
  // The tool starts where the plan was made to start from (wipe plan --start), else over the
  // region's middle.
  const Setup setup = make_setup(origin, normal, plan.start.value_or(plan.centre),
                                 for_the_arm ? plan.path : plan.outline, for_the_arm);
  auto cell = make_cell(setup, force_n);
  settle(*cell, 1000);
  std::ostringstream log;
  const bool logging = options.has("out");
  if (logging) {
    log << "t,x_des,y_des,x_meas,y_meas,phase,brake,placement,force_n,state,height_m,"
           "force_cmd_n,limits,q1,q2,q3,q4,q5,q6,q7,force_est_n,pass\n";
  }
  sim::BenchPerson person(setup.table, kDt);
  double phase_total = 0.0;  // periods: completed wraps + φ
  double phase_at_t0 = 0.0;
  double phase_at_t1 = 0.0;
  long wraps = 0;
  ForceFigures stroke_force;   // stroke cycles in contact (the paper's measure)
  ForceFigures contact_force;  // every sample in contact, transits included
  double worst_tracking = 0.0;
  std::vector<Eigen::Vector2d> stroke_points;
  double time = 0.0;

  // One pass: `pass_plan` prepared as the board prepares it (in the background, before the
  // execute request) and executed from where the tool is, from copy `from_copy` on, until
  // every copy is wiped and 0.5 s more, or its time limit. Returns when it was done (-1: not),
  // its period.
  struct PassEnd {
    double done_at = -1.0;
    double period_s = 0.0;
  };
  auto run_pass = [&](const LoadedPlan& pass_plan, int pass, const std::string& path,
                      std::size_t from_copy) {
    double scale_max = 0.0;
    for (const auto& c : pass_plan.copies) {
      scale_max = std::fmax(scale_max, c.scale);
    }
    TrajectoryGeneratorParameters<double> generator;
    PassEnd end;
    end.period_s = Controller::Executor::period_within_limits(primitive.models, primitive.period_s,
                                                              scale_max, generator.filter);
    generator.oscillator.step = kDt / end.period_s;
    generator.oscillator.braking_gain =
        options.number("braking-gain", generator.oscillator.braking_gain, 0.0, 1000.0);
    const auto execution = std::make_unique<Loop::Plan>();
    check(execution->prepare(primitive.models, generator, pass_plan.copies, pass_plan.via,
                             primitive.anchor, ExecutionLimits<double>{}, pass_plan.end),
          "'" + path + "' cannot be executed");
    // Generous: three periods per copy (braking, the filter's crossings) and a metre of
    // transit per copy at the transit speed.
    const auto copies = static_cast<double>(pass_plan.copies.size());
    const double time_limit = time + 3.0 * end.period_s * copies + copies / 0.15 + 20.0;
    LoopRequest request = LoopRequest::execute;  // with the first tick
    while (time < time_limit) {
      if (push.given && time >= push.t0 && time - kDt < push.t0) {
        person.push(Eigen::Vector2d(push.dx, push.dy), push.t1, cell->arm().tool_position());
        phase_at_t0 = phase_total;
      }
      const Controller::Tick& s =
          tick(*cell, person.force(time, cell->arm()), request, execution.get(),
               "'" + path + "' cannot be executed", from_copy);
      request = LoopRequest::none;
      if (s.wrapped) {
        ++wraps;
      }
      phase_total = static_cast<double>(wraps) + s.phase;
      if (push.given && time >= push.t1 && time - kDt < push.t1) {
        phase_at_t1 = phase_total;
      }
      const double contact = cell->arm().contact_normal_force();
      const bool stroke = s.execution == ExecutionState::stroke;
      if (stroke && contact > 0.0) {
        stroke_points.emplace_back(s.tool_plane.x(), s.tool_plane.y());
      }
      if (s.wrapped || (s.execution == ExecutionState::done && !stroke_points.empty())) {
        hull.add_stroke(stroke_points, plan.tool_radius_m);
        stroke_points.clear();
      }
      swept.press(setup.table.to_plane(cell->arm().tool_position()).head<2>(), contact, force_n,
                  tool_radius);
      if (contact > 0.0 && !person.disturbing() && s.execution != ExecutionState::done) {
        contact_force.add(contact, force_n);
      }
      if (stroke && contact > 0.0 && !person.disturbing()) {
        stroke_force.add(contact, force_n);
        worst_tracking = std::fmax(worst_tracking, (s.desired - s.tool_plane.head<2>()).norm());
      }
      if (logging) {
        log_row(log, time, s, contact, cell->arm().q(), pass);
      }
      progress(terminal, time,
               (pass > 1 ? "re-wipe, copy " : "copy ") + std::to_string(s.placement + 1) + "/" +
                   std::to_string(pass_plan.copies.size()));
      time += kDt;
      if (s.execution == ExecutionState::done && end.done_at < 0.0) {
        end.done_at = time;
      }
      if (end.done_at >= 0.0 && time > end.done_at + 0.5) {
        break;
      }
    }
    return end;
  };
  const PassEnd wiped = run_pass(plan, 1, plan_path, first_copy);
  const double done_at = wiped.done_at;
  const double period_s = wiped.period_s;
  const double swept_one_pass = swept.coverage();
  const double missed_one_pass = swept.missed_area_m2();
  const double hull_one_pass = hull.coverage();
  const ForceFigures stroke_force_one_pass = stroke_force;
  const ForceFigures contact_force_one_pass = contact_force;
  const long wraps_one_pass = wraps;
  std::optional<nlohmann::json> rewipe;
  if (options.has("rewipe") && done_at >= 0.0) {
    const double started = time;
    const ForceFigures contact_before = contact_force;
    try {
      rewipe = plan_and_run_rewipe(options, plan_path, primitive_path, swept,
                                   setup.table.to_plane(cell->arm().tool_position()).head<2>(),
                                   [&](const LoadedPlan& again, const std::string& path) {
                                     return run_pass(again, 2, path, 0).done_at;
                                   });
    } catch (const InputError& error) {
      // The wipe's figures still stand; the re-wipe says why it did not happen (exit 1).
      rewipe = nlohmann::json{{"rewipe_copies", 0},
                              {"rewipe_completed", false},
                              {"rewipe_plan", nullptr},
                              {"rewipe_error", error.what()}};
    }
    (*rewipe)["rewipe_swept_coverage"] = swept.coverage();
    (*rewipe)["rewipe_missed_area_m2"] = swept.missed_area_m2();
    (*rewipe)["rewipe_duration_s"] = time - started;
    ForceFigures pass_two;
    pass_two.sum = contact_force.sum - contact_before.sum;
    pass_two.error_sq = contact_force.error_sq - contact_before.error_sq;
    pass_two.samples = contact_force.samples - contact_before.samples;
    (*rewipe)["rewipe_force_mean_contact_n"] = pass_two.mean();
    (*rewipe)["rewipe_force_rms_err_contact_n"] = pass_two.rms_error();
  }
  if (terminal) {
    std::fprintf(stderr, "\r%60s\r", "");
  }
  if (logging) {
    write_atomically(*options.text("out"), log.str());
  }
  const auto& counters = cell->bench().link().bus().counters();
  nlohmann::json summary = {
      {"swept_coverage", swept_one_pass},
      {"hull_coverage", hull_one_pass},
      {"missed_area_m2", missed_one_pass},
      {"tool_radius_m", tool_radius},
      {"force_mean_n", stroke_force_one_pass.mean()},
      {"force_rms_err_n", stroke_force_one_pass.rms_error()},
      {"force_mean_contact_n", contact_force_one_pass.mean()},
      {"force_rms_err_contact_n", contact_force_one_pass.rms_error()},
      {"contact_samples", contact_force_one_pass.samples},
      {"duration_s", done_at >= 0.0 ? done_at : time},
      {"phase_advance_during_push",
       push.given ? nlohmann::json(phase_at_t1 - phase_at_t0) : nlohmann::json(nullptr)},
      {"completed", done_at >= 0.0},
      {"copies", plan.copies.size()},
      {"first_copy", first_copy},
      {"periods", wraps_one_pass},
      {"force_target_n", force_n},
      {"period_s", period_s},
      {"period_taught_s", primitive.period_s},
      {"tracking_error_max_m", worst_tracking},
      {"bus_crc_errors", counters.crc},
      {"bus_lost", counters.lost},
      {"link_state", static_cast<int>(cell->bench().link().state())},
      {"wipeable_samples", swept.wipeable_samples()}};
  if (logging) {
    summary["out"] = *options.text("out");
  }
  if (rewipe) {
    summary.update(*rewipe);
  }
  // Beside the keep-outs: the band not judged, and how near the pressing tool came (both passes).
  summary["keep_out_band_m"] = band;
  summary["keep_out_closest_m"] = swept.keep_out_closest_m()
                                      ? nlohmann::json(*swept.keep_out_closest_m())
                                      : nlohmann::json(nullptr);
  if (options.has("out-map")) {
    nlohmann::json map = swept.map();  // after the re-wipe too, with --rewipe
    map["passes"] = rewipe ? 2 : 1;
    map["tool_radius_m"] = tool_radius;
    map["swept_coverage"] = swept.coverage();
    map["force_target_n"] = force_n;
    write_atomically(*options.text("out-map"), map.dump());
    summary["out_map"] = *options.text("out-map");
  }
  std::cout << summary.dump() << '\n';
  return done_at >= 0.0 && (!rewipe || (*rewipe)["rewipe_completed"].get<bool>()) ? 0 : 1;
}

}  // namespace

int run_sim(const std::vector<std::string>& arguments) {
  const CommandLine options(
      arguments,
      {"primitive", "plan", "push", "out", "teach", "out-primitive", "kernels", "table-origin",
       "table-normal", "force", "resolution", "braking-gain", "tool-radius", "out-map",
       "rewipe-footprint", "resume-from"},
      {"rewipe"});
  const bool terminal = isatty(STDERR_FILENO) != 0;
  if (options.has("teach")) {
    return run_teach(options, terminal);
  }
  return run_wipe(options, terminal);
}

}  // namespace wiper::tools
