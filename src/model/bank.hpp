// The bank: a const description (grid, original profile, soil zones) and the per-run state
// that rutting changes (current profile, wheel-path envelope, rut extent), split as MuJoCo
// splits mjModel from mjData: one BankModel serves any number of runs, each with its BankState.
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

/// Per block of ProfileRef::kBlock grid points of a profile z: bounds that let a contact search
/// pass over the blocks a rim cannot touch (contact.cpp), each covering the interpolating cubic
/// between the block's points, not only the points (a change of z[k] moves the blocks of k - 1,
/// k and k + 1).
struct ProfileBlocks {
  std::vector<double> min;  ///< a lower bound of z' over the block
  std::vector<double> max;  ///< an upper bound of z' over the block
  /// The largest distance (in z') of the curve from the block's chord, the line through its
  /// first and last points: the curve lies in that line's band +- dev (0 on a straight bank).
  std::vector<double> dev;
  /// 1 where the profile is straight over every cell that meets the block, (k0 - 1, k0) to
  /// (k1, k1 + 1) for the block's points k0..k1: points k0 - 2 .. k1 + 2 on one line (to
  /// kLinearTol; the C1 cubic of a cell reads the two points on either side). There the contact
  /// search meets the rim in closed form (contact.cpp). Blocks within two points of the grid's
  /// ends are not marked.
  std::vector<unsigned char> linear;
  /// Per block: the last block of the run of consecutive linear blocks holding it (-1 where the
  /// block is not linear). Two linear neighbours share four points, so a run is one line: a
  /// window whose cells all lie in one run meets the rim in closed form (contact_runs).
  std::vector<int> linear_end;
  /// Departure from the line [m] below which points count as on it: round-off of a plane bank
  /// (~1e-16 m), far below the crossings' own 1e-12 m.
  static constexpr double kLinearTol = 1e-13;
  /// Recomputes block `block`, or every block when `block` < 0 (or the sizes changed). A change
  /// of z[k] moves the bounds of the blocks of k - 1 .. k + 1 and the flag of k - 2 .. k + 2.
  void update(const std::vector<double>& z, int block = -1);
};

/// A profile on the bank grid with its block bounds (ProfileBlocks).
struct ProfileRef {
  static constexpr int kBlock = 8;
  const double* z;                    ///< z' per grid point
  const double* block_min;            ///< ProfileBlocks::min
  const double* block_max;            ///< ProfileBlocks::max
  const double* block_dev;            ///< ProfileBlocks::dev
  const unsigned char* block_linear;  ///< ProfileBlocks::linear
  const int* block_linear_end;        ///< ProfileBlocks::linear_end
  int size;                           ///< grid points
  ProfileRef(const std::vector<double>& z_, const ProfileBlocks& b)
      : z(z_.data()),
        block_min(b.min.data()),
        block_max(b.max.data()),
        block_dev(b.dev.data()),
        block_linear(b.linear.data()),
        block_linear_end(b.linear_end.data()),
        size(static_cast<int>(z_.size())) {}
};

/// Soil constants derived once per zone for the soil-wheel integrals.
struct ZoneSoil {
  Soil soil;
  double tan_phi = 0.0;      ///< tan(friction angle)
  double inv_shear_k = 0.0;  ///< 1 / K [1/m]
};

class BankModel {
 public:
  /// Builds the grid from the parameters (explicit points or parametric shape).
  BankModel(const Bank& bank, double grid_spacing);

  double x0() const { return x0_; }
  double dx() const { return dx_; }
  double inv_dx() const { return inv_dx_; }  ///< 1 / dx, for grid lookups without a division
  int size() const { return static_cast<int>(original_.size()); }
  double x_at(int k) const { return x0_ + dx_ * k; }

  const std::vector<double>& original() const { return original_; }
  ProfileRef original_ref() const { return {original_, blocks_}; }
  const ProfileBlocks& original_blocks() const { return blocks_; }
  /// z' of the original profile at x (C1 cubic Hermite, see profile_z).
  double original_z(double x) const { return profile_z(original_, x, nullptr); }

  /// z' at x of a profile sampled on this grid: the C1 cubic Hermite through the grid points
  /// with central-difference slopes (Catmull-Rom); `slope` (may be null) gets dz'/dx. C1
  /// matters: with straight pieces the contact ends jump in slope at every grid point they
  /// cross, and the integrator's error control sees each of those kinks.
  double profile_z(const std::vector<double>& z, double x, double* slope) const {
    return profile_z(z.data(), x, slope);
  }
  /// The same for a profile given by its first element (size() points).
  double profile_z(const double* z, double x, double* slope) const;

  /// The cubic that profile_z evaluates on the grid cell holding x, in the cell's own
  /// coordinate f = (x - x_k) / dx: z' = c[0] + f (c[1] + f (c[2] + f c[3])) (level beyond the
  /// ends). A root search inside one cell evaluates it without locating the cell again.
  struct Cell {
    double xk;    ///< x' of the cell's left grid point
    double c[4];  ///< power-basis coefficients of the cubic Hermite in f
  };
  Cell profile_cell(const double* z, double x) const;

  /// Index range [lo, hi] of the grid points with x in [xa, xb], clamped to the grid;
  /// lo > hi when empty.
  void index_range(double xa, double xb, int& lo, int& hi) const {
    // Guesses by truncation (within one point of the answer, or clamped), then corrected
    // against x_at itself: (x - x0) / dx is not exactly k at grid points. Inline: the contact
    // search, the rut sweep and the body check call it several times per evaluation.
    const int n = size();
    const double sa = (xa - x0_) * inv_dx_, sb = (xb - x0_) * inv_dx_;
    lo = !(sa > 0.0) ? 0 : (sa >= n ? n : static_cast<int>(sa));  // (NaN: an empty range)
    hi = !(sb >= 0.0) ? -1 : (sb >= n - 1 ? n - 1 : static_cast<int>(sb));
    while (lo > 0 && x_at(lo - 1) >= xa) --lo;
    while (lo < n && x_at(lo) < xa) ++lo;
    while (hi < n - 1 && x_at(hi + 1) <= xb) ++hi;
    while (hi >= 0 && x_at(hi) > xb) --hi;
  }

  /// Soil zone index that applies at x' (zones apply below their end_x).
  int zone_at(double x) const;
  const std::vector<SoilZone>& zones() const { return zones_; }
  const ZoneSoil& zone_soil(int i) const { return zone_soil_[i]; }

  /// x' of the crest: the first grid point of maximum elevation (minimum z').
  double crest_x() const { return crest_x_; }
  /// x' of the bank's toe: the last grid point of the original profile, from its start to the
  /// crest, at the lowest elevation (largest z'); the start of the ramp of a parametric bank
  /// (to the grid spacing). Where the hold-gear-on-bank rule is measured from.
  double toe_x() const { return toe_x_; }

 private:
  double x0_ = 0.0;
  double dx_ = 0.01;
  double inv_dx_ = 100.0;
  double crest_x_ = 0.0;
  double toe_x_ = 0.0;
  std::vector<double> original_;
  ProfileBlocks blocks_;
  std::vector<SoilZone> zones_;
  std::vector<ZoneSoil> zone_soil_;
};

/// What one run changes in the bank (changed between accepted steps only, MODEL-NOTES 2.12).
struct BankState {
  explicit BankState(const BankModel& model);

  /// Current (rutted) profile z' per grid point. Whoever changes it updates current_blocks for
  /// the blocks changed (rut.cpp does).
  std::vector<double> current;
  ProfileBlocks current_blocks;
  ProfileRef current_ref() const { return {current, current_blocks}; }
  /// Per grid point: z' of the lowest rim point that has passed over it, the lower envelope of
  /// the wheels' swept rims (MODEL-NOTES 2.22); -inf where none has.
  std::vector<double> envelope;
  /// Lowest and highest x' at which the current profile differs from the original (+inf and
  /// -inf while untouched): contact skips the current-profile search where the bank is intact.
  double rut_lo = 1e300;
  double rut_hi = -1e300;

  /// z' of the current profile at x (and its slope if `slope` is not null).
  double current_z(const BankModel& model, double x, double* slope = nullptr) const {
    return model.profile_z(current, x, slope);
  }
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
