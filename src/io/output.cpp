// summary.json, timing.json, history.csv, bank.csv, inputs.json (see egress/io/output.hpp).
#include "egress/io/output.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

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

std::optional<BankGrid> bank_grid_from(std::string_view name) {
  if (name == "thinned") return BankGrid::thinned;
  if (name == "full") return BankGrid::full;
  return std::nullopt;
}

namespace {

/// The grid points a thinned bank.csv keeps (write_bank_csv), given both profiles' elevations.
/// One pass (a "swinging door"): from the last row kept, a, the slopes (per grid step) of the
/// lines through a that pass within h of every straight point since a form an interval per
/// profile; the chord from a to a later point fits while its slope lies in both intervals.
/// When the chord to k no longer fits, k - 1 is kept and becomes a; a point that is not
/// straight is kept.
std::vector<unsigned char> thinned_rows(const std::vector<double>& original,
                                        const std::vector<double>& current) {
  const std::size_t n = original.size();
  std::vector<unsigned char> keep(n, 0);
  if (n == 0) return keep;
  keep.front() = keep.back() = 1;
  const double h = 0.5 * kBankCsvTolerance;
  const auto straight = [&](std::size_t k) {
    return k > 0 && k + 1 < n && original[k] == current[k] &&
           std::abs(original[k] - 0.5 * (original[k - 1] + original[k + 1])) <= h &&
           std::abs(current[k] - 0.5 * (current[k - 1] + current[k + 1])) <= h;
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::size_t a = 0;
  double lo_o = -kInf, hi_o = kInf, lo_c = -kInf, hi_c = kInf;
  const auto restart = [&](std::size_t k) {
    keep[k] = 1;
    a = k;
    lo_o = lo_c = -kInf;
    hi_o = hi_c = kInf;
  };
  for (std::size_t k = 1; k < n; ++k) {
    double step = 1.0 / static_cast<double>(k - a);
    const double so = (original[k] - original[a]) * step, sc = (current[k] - current[a]) * step;
    if (!(so >= lo_o && so <= hi_o && sc >= lo_c && sc <= hi_c)) {
      restart(k - 1);  // the chord from a to k - 1 fitted (k - 1 > a: the chord to a + 1 fits)
      step = 1.0;
    }
    if (!straight(k)) {
      restart(k);
      continue;
    }
    lo_o = std::max(lo_o, (original[k] - h - original[a]) * step);
    hi_o = std::min(hi_o, (original[k] + h - original[a]) * step);
    lo_c = std::max(lo_c, (current[k] - h - current[a]) * step);
    hi_c = std::min(hi_c, (current[k] + h - current[a]) * step);
  }
  return keep;
}

}  // namespace

void write_bank_csv(std::ostream& out, const RunResult& result, const RunInputs& inputs,
                    BankGrid grid) {
  const BankSnapshot& b = result.bank;
  const double water = inputs.bank.water_level;
  const std::size_t n = b.original.size();
  std::vector<double> original(n), current(n);
  for (std::size_t k = 0; k < n; ++k) {
    original[k] = water - b.original[k];
    current[k] = water - (k < b.current.size() ? b.current[k] : b.original[k]);
  }
  const std::vector<unsigned char> keep =
      grid == BankGrid::thinned ? thinned_rows(original, current) : std::vector<unsigned char>();
  out << "x_m,original_elevation_m,current_elevation_m\n";
  // One buffer for the whole file, and an unrutted point's elevation formatted once for both
  // columns: the shortest-form formatting is most of egress-sim's output cost.
  std::string text;
  text.reserve(64 * n);
  for (std::size_t k = 0; k < n; ++k) {
    if (!keep.empty() && !keep[k]) continue;
    append_double(text, b.x0 + b.dx * static_cast<double>(k));
    text += ',';
    const std::size_t from = text.size();
    append_double(text, original[k]);
    text += ',';
    if (current[k] == original[k] && std::signbit(current[k]) == std::signbit(original[k])) {
      text.append(text, from, text.size() - 1 - from);  // the same text
    } else {
      append_double(text, current[k]);
    }
    text += '\n';
  }
  out << text;
}

void write_run_outputs(const fs::path& dir, const RunResult& result, const RunInputs& inputs,
                       const OutputOptions& options) {
  make_folder(dir);
  write_file(dir / "summary.json",
             [&](std::ostream& o) { o << pretty(summary_json(result, inputs)) << '\n'; });
  write_file(dir / "timing.json",
             [&](std::ostream& o) { o << pretty(timing_json(result)) << '\n'; });
  write_file(dir / "history.csv", [&](std::ostream& o) { write_history_csv(o, result, inputs); });
  write_file(dir / "bank.csv",
             [&](std::ostream& o) { write_bank_csv(o, result, inputs, options.bank_grid); });
}

void write_run_outputs(const fs::path& dir, const RunResult& result, const RunInputs& inputs,
                       const nlohmann::json& resolved_doc, const OutputOptions& options) {
  write_run_outputs(dir, result, inputs, options);
  write_file(dir / "inputs.json", [&](std::ostream& o) { o << pretty(resolved_doc) << '\n'; });
}

}  // namespace egress::io
