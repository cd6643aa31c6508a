// Rutting (report IV, OUTPUT; MODEL-NOTES 2.12, 2.17, 2.18, 2.22): between accepted steps
// only, the wheels' swept rims are recorded and the soil they have left is lowered to them.
//
// The rut is a property of the path the wheel took, not of where the integrator stopped.
// After each accepted step the wheel centre's path inside the step is sampled from the
// integrator's dense output at a fixed spatial resolution (at most a quarter of the grid
// spacing between samples, in x and in z), and every sample's rim updates the envelope:
// envelope[k] = max over samples of z'_c + sqrt(r^2 - (x_k - x_c)^2) (z' down). Between two
// samples d apart the envelope of the true path lies at most d^2 / (8 r) below the sampled
// one (3e-6 m for d = 2.5 mm, r = 0.37 m), and the samples do not depend on the step pattern
// beyond that, so the rut converges with the grid whatever the tolerance.
//
// The current profile is then lowered to the envelope only outside the wheel's loading arc
// and a guard band of 2.5 grid spacings around it: the C1 profile between two grid points
// reads the points on either side, so the loaded patch, clipped at the arc edge, is exactly
// what it was and the derivative at the step's end does not change by rutting (2.18).
#pragma once

#include "egress/model/params.hpp"
#include "model/bank.hpp"

namespace egress {

/// Records one rim position (centre (xc, zc), radius r) in the envelope, wherever the rim is
/// below the current profile (elsewhere it can never cut: the current profile only deepens),
/// for the grid points with x - xc in [wa, wb] (default: the whole lower rim).
void sweep_rim(const BankModel& model, BankState& state, double r, double xc, double zc,
               double wa = -1e300, double wb = 1e300);

/// Records a step's path of m rim centres (xs[j], zs[j]), the last the step's end: each
/// intermediate sample over its intermediate_window (margin one grid spacing), then the end over
/// the sweep window [wa, wb] (x - xc): the envelope sweeping every sample over [wa, wb] leaves.
void sweep_path(const BankModel& model, BankState& state, double r, const double* xs,
                const double* zs, int m, double wa, double wb);

/// The window [wa, wb] of x - xc in which a wheel rolling with loading direction psi
/// (soil_wheel.hpp) can cut the soil: its loading arc, widened by the rut guard band (the rim
/// moves into the soil only there; behind it the rim leaves its rut).
void cutting_window(double r, double psi, double grid_spacing, double& wa, double& wb);

/// The part [lo, hi] of a sweep window [wa, wb] (x - xc) that an intermediate path sample at
/// (xc, zc) must sweep, when the path's end (x1, z1) is swept with the same window after it:
/// beyond it the end's rim is at least as deep. For the end ahead by d = x1 - xc > 0, at
/// X = x - xc the two rim depths differ by sqrt(r^2 - (X - d)^2) - sqrt(r^2 - X^2) >=
/// d (X - d / 2) / r (for X >= d / 2), which covers the sample's excess depth zc - z1 once
/// X >= d / 2 + r max(0, zc - z1) / d; the point must lie in the end's window too (X - d >= wa).
/// Mirrored for d < 0; the whole window for d = 0. `margin` widens the part (round-off).
void intermediate_window(double r, double xc, double zc, double x1, double z1, double wa, double wb,
                         double margin, double& lo, double& hi);

/// Number of path samples for a wheel centre that moved by (dx, dz) over a step: spacing at
/// most grid_spacing / 4 in x and in z, at least one sample, at most 256.
int path_samples(double dx, double dz, double grid_spacing);

/// Lowers the current profile to the envelope (less `recovery` times the rut depth below the
/// original) outside the loading arc for direction psi (soil_wheel.hpp) and its guard band.
/// Returns true if anything changed.
bool rut_bank(const BankModel& model, BankState& state, double r, double xc, double psi,
              double recovery);

}  // namespace egress
