// summary.json, timing.json, history.csv, bank.csv, inputs.json (see egress/io/output.hpp).
#include "egress/io/output.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <stdexcept>
#include <string>

#include "egress/io/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/number.hpp"
#include "io/units.hpp"

namespace egress::io {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

ordered_json number_or_null(double x) {
  return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr);
}

void cell(std::string& row, double x) {
  row += ',';
  append_double(row, x);
}

void cell(std::string& row, long long i) {
  row += ',';
  append_integer(row, i);
}

/// 2-space indented JSON; invalid UTF-8 in strings is replaced rather than thrown on.
template <typename Json>
std::string pretty(const Json& j) {
  return j.dump(2, ' ', false, Json::error_handler_t::replace);
}

/// Writes `write(stream)` to `path` whole or not at all (io::AtomicFile).
template <typename Write>
void write_file(const fs::path& path, Write write) {
  AtomicFile f(path);
  write(f.stream());
  f.commit();
}

}  // namespace

ordered_json summary_json(const RunResult& r, const RunInputs& inputs) {
  ordered_json s;
  s["name"] = inputs.name;
  s["outcome"] = to_string(r.outcome);
  s["reason"] = r.reason;
  s["egress_time_s"] = r.egressed ? number_or_null(r.egress_time) : ordered_json(nullptr);
  s["end_time_s"] = number_or_null(r.end_time);
  s["final_x_m"] = number_or_null(r.final_x);
  s["max_pitch_deg"] = number_or_null(radians_to_degrees(r.max_pitch));
  s["min_pitch_deg"] = number_or_null(radians_to_degrees(r.min_pitch));
  s["max_slip"] = number_or_null(r.max_slip);
  s["max_sinkage_m"] = number_or_null(r.max_sinkage);
  s["max_engine_rpm"] = number_or_null(rad_per_s_to_rpm(r.max_engine_speed));
  s["gear_changes"] = r.gear_changes;
  s["steps"] = r.steps;
  s["rejected_steps"] = r.rejected_steps;
  s["derivative_evaluations"] = r.derivative_evaluations;
  s["goal_x_m"] = number_or_null(r.goal_x);
  s["first_contact_time_s"] =
      r.first_contact_time < 0 ? ordered_json(nullptr) : number_or_null(r.first_contact_time);
  s["min_gear"] = r.min_gear;
  s["max_gear"] = r.max_gear;
  s["min_climb_speed_m_s"] = number_or_null(r.min_climb_speed);
  return s;
}

ordered_json timing_json(const RunResult& r) {
  ordered_json t;
  t["wall_time_s"] = number_or_null(r.wall_time);
  return t;
}

void write_history_csv(std::ostream& out, const RunResult& result, const RunInputs& inputs) {
  const std::size_t n_axles = inputs.vehicle.axles.size();
  const double rim_radius = n_axles > 0 ? inputs.vehicle.axles.front().wheel.radius : 0.0;
  const double water = inputs.bank.water_level;

  std::string header =
      "t_s,x_m,elevation_m,pitch_deg,surge_speed_m_s,heave_speed_m_s,pitch_rate_deg_s,"
      "wheel_speed_rad_s,wheel_rim_speed_m_s,gear,engine_rpm,wheel_torque_N_m,body_buoyancy_N";
  for (std::size_t i = 1; i <= n_axles; ++i) {
    const std::string a = ",axle" + std::to_string(i) + '_';
    for (const char* column : {"x_m", "elevation_m", "suspension_m", "sinkage_m", "slip",
                               "normal_force_N", "thrust_N", "spin_drag_N_m", "buoyancy_N"}) {
      header += a + column;
    }
  }
  out << header << '\n';

  std::string row;
  for (const HistoryRow& h : result.history) {
    row.clear();
    append_double(row, h.t);
    cell(row, h.x);
    cell(row, water - h.z);
    cell(row, radians_to_degrees(h.pitch));
    cell(row, h.u);
    cell(row, h.w);
    cell(row, radians_to_degrees(h.pitch_rate));
    cell(row, h.wheel_speed);
    cell(row, h.wheel_speed * rim_radius);
    cell(row, static_cast<long long>(h.gear));
    cell(row, rad_per_s_to_rpm(h.engine_speed));
    cell(row, h.wheel_torque);
    cell(row, h.body_buoyancy);
    for (std::size_t i = 0; i < n_axles; ++i) {
      if (i >= h.axles.size()) {  // a short row keeps the column count
        row += ",,,,,,,,,";
        continue;
      }
      const AxleSample& a = h.axles[i];
      cell(row, a.x);
      cell(row, water - a.z);
      cell(row, a.suspension_z);
      cell(row, a.sinkage);
      cell(row, a.slip);
      cell(row, a.normal_force);
      cell(row, a.thrust);
      cell(row, a.spin_drag);
      cell(row, a.buoyancy);
    }
    row += '\n';
    out << row;
  }
}

void write_bank_csv(std::ostream& out, const RunResult& result, const RunInputs& inputs) {
  const BankSnapshot& b = result.bank;
  const double water = inputs.bank.water_level;
  out << "x_m,original_elevation_m,current_elevation_m\n";
  // One buffer for the whole file, and an unrutted point's elevation formatted once for both
  // columns (more than half the grid on a run that stops on the bank): the shortest-form
  // formatting is most of egress-sim's output cost.
  std::string text;
  text.reserve(64 * b.original.size());
  for (std::size_t k = 0; k < b.original.size(); ++k) {
    append_double(text, b.x0 + b.dx * static_cast<double>(k));
    text += ',';
    const std::size_t from = text.size();
    const double original = water - b.original[k];
    append_double(text, original);
    const double current = water - (k < b.current.size() ? b.current[k] : b.original[k]);
    text += ',';
    if (current == original && std::signbit(current) == std::signbit(original)) {  // same text
      text.append(text, from, text.size() - 1 - from);
    } else {
      append_double(text, current);
    }
    text += '\n';
  }
  out << text;
}

void write_run_outputs(const fs::path& dir, const RunResult& result, const RunInputs& inputs) {
  make_folder(dir);
  write_file(dir / "summary.json",
             [&](std::ostream& o) { o << pretty(summary_json(result, inputs)) << '\n'; });
  write_file(dir / "timing.json",
             [&](std::ostream& o) { o << pretty(timing_json(result)) << '\n'; });
  write_file(dir / "history.csv", [&](std::ostream& o) { write_history_csv(o, result, inputs); });
  write_file(dir / "bank.csv", [&](std::ostream& o) { write_bank_csv(o, result, inputs); });
}

void write_run_outputs(const fs::path& dir, const RunResult& result, const RunInputs& inputs,
                       const nlohmann::json& resolved_doc) {
  write_run_outputs(dir, result, inputs);
  write_file(dir / "inputs.json", [&](std::ostream& o) { o << pretty(resolved_doc) << '\n'; });
}

}  // namespace egress::io
