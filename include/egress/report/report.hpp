// egress-report: pictures and a self-contained page from an output folder of egress-sim,
// egress-study or egress-optimize (docs/report.md).
//
// The report reads files only (summary.json, history.csv, bank.csv, inputs.json; summary.csv,
// manifest.json; best.json, evaluations.csv, comparison.csv) and writes DIR/report.html and
// DIR/figures/<name>.svg and .png. Figures are drawn with PLplot (svg driver for the vector
// figure inlined in the page, pngcairo for the bitmap). Same folder, same SVG bytes.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "egress/io/errors.hpp"

namespace egress::report {

enum class FolderKind { run, study, optimisation, unknown };

/// Recognises an output folder by its files: best.json, evaluations.csv or comparison.csv ->
/// optimisation; summary.csv, summary.partial.csv or journal.csv -> study; summary.json or
/// history.csv -> run.
FolderKind detect(const std::filesystem::path& dir);

/// Writes the report of `dir` into `out` (report.html and figures/; empty: `dir` itself).
/// Missing or partial inputs give a report of what is there with a note of what is missing
/// on `log`. Throws io::InputError when `dir` is not a folder, not an output folder, or holds
/// nothing usable (the problem names the folder and what is missing), io::OutputError when
/// report.html or a figure cannot be written (the path). Log lines on `log`; the last names
/// report.html. (egress-report's main() maps the errors to the exit codes of io/errors.hpp.)
void make_report(const std::filesystem::path& dir, const std::filesystem::path& out,
                 std::ostream& log);
inline void make_report(const std::filesystem::path& dir, std::ostream& log) {
  make_report(dir, {}, log);
}

// ---- The vehicle-on-bank scene (exposed for tests: geometry is checked numerically).

struct Point {
  double x = 0.0, y = 0.0;  ///< x [m], elevation [m]
};

/// One snapshot of the vehicle: wheel centres, radii and body outline at time t.
struct VehicleSnapshot {
  double t = 0.0;
  std::string label;                            ///< "t = 1.35 s (first contact)"
  std::vector<Point> wheel_centres;             ///< per axle
  std::vector<double> wheel_radii;              ///< per axle [m]
  std::vector<std::vector<Point>> boxes;        ///< body boxes, 4 corners each (closed polygon)
  std::vector<std::pair<Point, Point>> struts;  ///< body attachment -> wheel centre, per axle
  int colour = 0;  ///< PLplot cmap0 index (readable on white: no yellow)
  /// The label's anchor (the middle of its text height, world coordinates) and its box on the page
  /// (points from the bottom-left corner; width estimated generously from the font size), placed
  /// so that no two labels overlap.
  Point label_at;
  double label_x0 = 0, label_x1 = 0, label_y0 = 0, label_y1 = 0;
};

struct Scene {
  std::vector<Point> original;  ///< bank profile before the run
  std::vector<Point> current;   ///< rutted profile at the end
  double water_level = 0.0;
  double goal_x = std::numeric_limits<double>::quiet_NaN();  ///< the goal line (summary's goal_x_m)
  std::vector<double> zone_ends;  ///< x where soil zones end (all but the last)
  std::vector<VehicleSnapshot> snapshots;
  /// World window [m] and the page (points) and viewport (fraction of the page) it is drawn
  /// in: a world point (x, y) lands at page x = W (vx0 + (x - x0) / (x1 - x0) (vx1 - vx0)),
  /// y measured up from the bottom of the page likewise.
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  double page_w = 1000, page_h = 520;
  double vx0 = 0.09, vx1 = 0.98, vy0 = 0.17,
         vy1 = 0.88;  ///< the key sits above vy1, outside the data
};

/// The scene of a run folder (bank.csv, history.csv, inputs.json, summary.json); throws
/// std::runtime_error naming a missing or malformed file.
Scene vehicle_scene(const std::filesystem::path& run_dir);

}  // namespace egress::report
