// The bank: original and current (rutted) profile on a uniform grid, soil zones, water.
//
// Report, section II "The Bank" and IV "OUTPUT": the profile is given by points P_i and
// smoothed by a cubic through four consecutive straddling points; soil zones are bounded by
// x' values S_i (the zone applies to the left of its boundary); the current profile is
// lowered to the wheel surface after accepted steps only, the original is kept (MODEL-NOTES
// 2.12). Heights are z' (down positive, 0 at the water surface). Outside the grid the profile
// continues level with its end values.
#pragma once

#include <vector>

#include "egress/model/params.hpp"

namespace egress {

class BankProfile {
 public:
  /// Builds the grid from the parameters (explicit points or parametric shape).
  BankProfile(const Bank& bank, double grid_spacing);

  double x0() const { return x0_; }
  double dx() const { return dx_; }
  int size() const { return static_cast<int>(original_.size()); }
  double x_at(int k) const { return x0_ + dx_ * k; }

  const std::vector<double>& original() const { return original_; }
  /// Per grid point: z' of the lowest rim point that has passed over it (the envelope of the
  /// wheels' paths; -inf where none has). Rutting lowers the current profile to it.
  const std::vector<double>& trace() const { return trace_; }
  std::vector<double>& trace_mutable() { return trace_; }
  const std::vector<double>& current() const { return current_; }
  std::vector<double>& current_mutable() { return current_; }

  /// z' of the original / current profile at x: the C1 cubic Hermite through the grid points
  /// with central-difference slopes (Catmull-Rom). C1 matters: with straight pieces the contact
  /// ends jump in slope at every grid point they cross, and the integrator's error control
  /// sees each of those kinks (40 % of steps rejected before this was smooth).
  double original_z(double x) const { return interp(original_, x, nullptr); }
  double current_z(double x) const { return interp(current_, x, nullptr); }
  /// Value and slope dz'/dx of a profile at x.
  double z_and_slope(bool current, double x, double& slope) const {
    return interp(current ? current_ : original_, x, &slope);
  }

  /// Index range [lo, hi] of the grid points with x in [xa, xb], clamped to the grid;
  /// lo > hi when empty.
  void index_range(double xa, double xb, int& lo, int& hi) const;

  /// Soil zone index that applies at x' (zones apply below their end_x).
  int zone_at(double x) const;
  const std::vector<SoilZone>& zones() const { return zones_; }

  /// x' of the crest: the first grid point of maximum elevation (minimum z').
  double crest_x() const;

  /// Lowest x' of the grid at which the current profile differs from the original
  /// (+inf if none) and the highest (-inf if none); kept by the rutting code so that
  /// contact can skip the current-profile search where the bank is untouched.
  double rut_lo = 1e300;
  double rut_hi = -1e300;

 private:
  double interp(const std::vector<double>& z, double x, double* slope) const;

  double x0_ = 0.0;
  double dx_ = 0.01;
  std::vector<double> original_;
  std::vector<double> current_;
  std::vector<double> trace_;
  std::vector<SoilZone> zones_;
};

/// The report's profile smoothing (BNKPRO): on [x_k, x_k+1] the cubic through the four
/// straddling points P_k-1..P_k+2; at the ends the first or last four points. Returns
/// elevation at x (x clamped to the point range).
double smooth_profile_elevation(const std::vector<double>& px, const std::vector<double>& pz,
                                double x);

/// Elevation of a parametric bank at x: stream bed, ramp, optional circular crest, top.
double parametric_elevation(const ParametricBank& shape, double x);

/// x-extent of a parametric bank [m].
void parametric_extent(const ParametricBank& shape, double& x_min, double& x_max);

}  // namespace egress
