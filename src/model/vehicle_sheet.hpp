// The vehicle and scenario sheet of a run, computed without simulating (egress-sim --check),
// and the plausibility warnings every program prints before it runs.
//
// Everything here is a closed form on the run's parameters (SI units, the engine's frames):
//  - static axle loads on flat, dry ground: the sprung mass on linear springs, a rigid body
//    (heave a, pitch b) with spring compression d_i = a + b x_i solving
//    sum k_i d_i = M_s g and sum k_i d_i x_i = 0 (moments about the CG); the ground load of
//    axle i is k_i d_i + M_ui g. Bump stops are not in the solve: the sheet reports whether the
//    static deflection reaches them (travel = free position - bump-stop position);
//  - the static pose on flat ground: contact depth below the CG of axle i is
//    z_R,i - d_i + r_i; a straight line through these (least squares) gives the CG height
//    (its value at x = 0) and the static pitch;
//  - approach, departure and break-over angles from the body boxes' corners and edges in that
//    pose (the static case of the body interference below): the angle of the line tangent to a tyre
//    through a body point, beta + asin(r / R) with R, beta the distance and direction from the
//    wheel centre; break-over = min over points between two axles of the two tangent angles' sum;
//  - displaced volume: boxes (length x height x width) plus tyres (pi (r^2 - r_R^2) b per
//    wheel); the float ratio rho g V / (M g); the water depth at which the buoyancy of the
//    vehicle in its static pose equals its weight (bisection on exact box and circle-segment
//    areas), against the water depth at the start;
//  - fording depth against the water: the deepest water under a wheel centre at the start and
//    over the bank ahead, up to the goal (the run's rule, sim/outcome_monitor.hpp);
//  - body interference: the rigid vehicle with its suspension static, each axle on its bump
//    stop and all on their bump stops, set on the bank profile on two of its wheels (each
//    wheel's centre on the envelope of the profile it rolls on, the polyline of the profile at
//    the run's grid spacing; the other wheels clear of the ground) and swept every 2 cm of its
//    rear support wheel over the bank's whole non-level part (toe, ramp, crest, with its
//    radius); the smallest vertical clearance of every box edge (sampled every 1 cm) above the
//    profile, refined around the worst pose by golden section. The classic angles of that pose
//    family come from the whole outline too, in the frame of the ground line tangent to the
//    outermost tyres;
//  - tractive effort per gear at the wheels, max map torque x G_i G_F eta_G eta_F / r (r of
//    axle 1, whose wheels set the spin speed), against the grade resistance M g sin(slope).
// No JSON here; io/sheet prints it with file names and JSON paths.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "egress/model/params.hpp"

namespace egress {

struct AxleSheet {
  double x = 0.0;                    ///< forward of the CG [m]
  double ground_load = 0.0;          ///< static wheel-ground load of the axle [N]
  double load_fraction = 0.0;        ///< of the vehicle's weight [-]
  double static_deflection = 0.0;    ///< spring compression from its free position [m]
  double travel_to_bump_stop = 0.0;  ///< free position - bump-stop position [m]
  bool on_bump_stop = false;         ///< static deflection >= travel
};

struct GearSheet {
  int gear = 1;                  ///< 1-based
  double overall_ratio = 0.0;    ///< G_i G_F [-]
  double tractive_effort = 0.0;  ///< at the wheels, max map torque [N]
  double effort_to_grade = 0.0;  ///< tractive_effort / (M g sin(slope)) [-]
  double top_speed = 0.0;        ///< at the highest map speed [m/s]
};

/// Where one part of the body outline comes nearest the bank over the sweep.
struct PartClearance {
  /// Smallest vertical clearance above the bank [m]; negative: that far into the bank;
  /// +infinity if no pose brought that part over the bank.
  double clearance = std::numeric_limits<double>::infinity();
  double at_x = 0.0;   ///< bank x of the outline point [m]
  double cg_x = 0.0;   ///< CG x of the pose [m]
  double pitch = 0.0;  ///< pitch of the pose, nose up [rad]
  int box = 0;         ///< body box of the point (0-based)
};

/// The parts of the outline (InterferenceCase::parts): ahead of the front axle (approach),
/// behind the rear axle (departure), between the axles (break-over).
enum BodyPart : int { front_overhang = 0, rear_overhang = 1, belly = 2 };
inline constexpr int kBodyParts = 3;
/// "front overhang", "rear overhang", "belly".
const char* body_part_name(int part);
/// "approach", "departure", "break-over".
const char* body_part_angle(int part);

/// The body outline against the bank with the suspension in one position (vehicle_sheet.hpp,
/// "body interference"): the classic angles from the whole outline, and per part the smallest
/// vertical clearance above the bank over a quasi-static sweep of the rigid vehicle, on its
/// wheels, across the bank's toe and crest.
struct InterferenceCase {
  std::string suspension;        ///< "static", "all axles on their bump stops", ...
  double approach_angle = 0.0;   ///< [rad]; pi/2 if no outline point is ahead of the front axle
  double departure_angle = 0.0;  ///< [rad]; pi/2 if none behind the rear axle
  double breakover_angle = 0.0;  ///< [rad]; pi if no outline point is between two axles
  PartClearance parts[kBodyParts];
  /// The least clearance of the three parts [m].
  double clearance() const;
};

struct VehicleSheet {
  double total_mass = 0.0;        ///< sprung + unsprung [kg]
  double weight = 0.0;            ///< total_mass g [N]
  double wheelbase = 0.0;         ///< first to last axle [m]
  double cg_height = 0.0;         ///< above flat ground, static [m]
  double static_pitch = 0.0;      ///< on flat ground, nose up positive [rad]
  double vehicle_height = 0.0;    ///< top of the highest box above flat ground, static [m]
  std::vector<AxleSheet> axles;   ///< in the order of the vehicle file
  double approach_angle = 0.0;    ///< [rad]; pi/2 if no body point is ahead of the front axle
  double departure_angle = 0.0;   ///< [rad]; pi/2 if none behind the rear axle
  double breakover_angle = 0.0;   ///< [rad]; pi if no body point is between two axles
  double bank_slope = 0.0;        ///< steepest slope of the bank profile [rad]
  double displaced_volume = 0.0;  ///< boxes and tyres, fully submerged [m^3]
  double float_ratio = 0.0;       ///< rho g V / (M g) [-]; > 1: floats when submerged
  double float_depth = 0.0;       ///< water depth above ground at which it floats [m]; NaN if never
  double start_ground_elevation = 0.0;  ///< under the CG at the start [m]
  double start_water_depth = 0.0;       ///< water level - start ground elevation [m]
  double bank_top_elevation = 0.0;
  double toe_x = 0.0;  ///< where the profile starts to rise [m]
  /// The driver's hold-gear-on-bank rule (NaN without one): the engine's toe (BankModel::toe_x,
  /// on the run's bank grid) and the CG x from which the rule engages, toe - from_toe [m].
  double hold_toe_x = std::numeric_limits<double>::quiet_NaN();
  double hold_from_x = std::numeric_limits<double>::quiet_NaN();
  double grade_resistance = 0.0;  ///< M g sin(bank_slope) [N]
  std::vector<GearSheet> gears;   ///< every gear of the vehicle
  /// Fording depth of the vehicle file (infinity: none) and the water it meets: the deepest
  /// water under a wheel centre at the start (the static pose at the start x, level), and the
  /// deepest water over the bank from the start's rearmost wheel centre to the goal, with its x
  /// (water_under_wheels' measure: water surface above the original profile) [m].
  double fording_depth = std::numeric_limits<double>::infinity();
  double start_wheel_water_depth = 0.0;
  double deepest_water_ahead = 0.0;
  double deepest_water_x = 0.0;
  /// The body against the bank: static, each axle alone on its bump stop, all on their bump
  /// stops (one case for a single axle: static and all on the stops).
  std::vector<InterferenceCase> interference;
};

/// The sheet of a run (run.bank and run.vehicle valid, as after parse_run). `body_sweep`: the
/// body interference cases too (VehicleSheet::interference; the sweep takes some 10-50 ms, for
/// egress-sim --check only: the warnings every program prints for each run go without it).
VehicleSheet vehicle_sheet(const RunInputs& run, bool body_sweep = false);

/// What a plausibility warning is about (io maps it to a JSON path).
enum class WarningSubject {
  bank_slope,
  soil_moduli,
  soil_cohesion,
  water_level,
  start_x,
  fording_depth,      ///< the water the run meets reaches the vehicle's fording depth
  body_interference,  ///< the body outline can reach the bank (InterferenceCase)
};

/// A valid but implausible input. Warnings never change a result.
struct PlausibilityWarning {
  WarningSubject subject;
  std::size_t zone = 0;  ///< soil zone index for soil_* subjects, box index for body_interference
  std::string text;      ///< what looks wrong and why, with the numbers
};

/// Warnings for inputs that are valid but probably typed wrong: a bank slope below 1 deg or
/// one whose value in degrees looks like radians (<= pi/2), soil moduli kphi below
/// 1e4 N/m^(n+2) (every soil of Wong's Table 2.3 has more than 4e4; in kN units they are
/// below 6e3), a cohesion in (0, 100) Pa (kPa units), water above the bank top, water deeper on
/// the bank top than the vehicle is high (it would "egress" submerged), a start position (CG)
/// past the toe of the bank, water at the start deeper than the vehicle's float depth (it
/// starts afloat), water under a wheel centre, at the start or ahead of it up to the goal, at or
/// above the vehicle's fording depth, and (only where the sheet has them,
/// vehicle_sheet(run, true)) each body interference case whose outline reaches the bank.
/// (Starting under water is the normal case: not warned.)
std::vector<PlausibilityWarning> plausibility_warnings(const RunInputs& run,
                                                       const VehicleSheet& sheet);

}  // namespace egress
