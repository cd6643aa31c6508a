// The rut sweep's shortcut for intermediate path samples (intermediate_window, rut.hpp): the
// envelope it leaves is exactly the one of sweeping every sample over its whole window.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bank_fixture.hpp"
#include "model/rut.hpp"

namespace egress {
namespace {

using test::BankFixture;

Bank level_bank() {
  Bank b;
  b.points_x = {-5.0, -2.0, 2.0, 5.0};
  b.points_elevation = {-1.0, -1.0, -1.0, -1.0};
  b.zones = {SoilZone{1e300, Soil{}}};
  return b;
}

// Paths of a 0.37 m rim over a level bank with a 20 deg ramp from x = 0 (z' = 1 - 0.36 x):
// rolling forward on the level, climbing the ramp, descending it, backing, sinking while
// creeping forward, backing while rising, and fast (6 cm steps, more than the guard band's
// 2.5 cm twice over) on the level and up the ramp, each as 40 steps of 12 samples. The
// envelope with the intermediate samples swept only over intermediate_window, the step ends
// over the whole window, equals bit for bit the envelope of every sample over the whole window
// (the windows: the loading arc of forward or backward rolling with the guard band), and so does
// sweep_path given each step's samples at once. And the
// shortcut is one: on the level, forward, the intermediate sweeps cover less than a fifth of
// the window.
TEST(Rut, IntermediateSamplesSweepOnlyWhereTheStepEndDoesNotReach) {
  const double dx = 0.01, r = 0.37;
  struct Path {
    double x0, dxs, z_of_x_slope, dz_extra;  // x per sample, z' = 1 - slope max(x, 0) - r + sink
  };
  const std::vector<Path> paths = {{-1.0, 0.0025, 0.0, 0.0},      // level, forward
                                   {-0.5, 0.0025, 0.364, 0.0},    // climbing
                                   {0.8, -0.0025, 0.364, 0.0},    // descending, backwards
                                   {-0.2, -0.002, 0.0, 0.0},      // backing on the level
                                   {-1.0, 0.0008, 0.0, 0.0002},   // creeping forward, sinking
                                   {0.3, -0.0025, 0.0, -0.0003},  // backing, rising at 12 %
                                   {-1.0, 0.005, 0.0, 0.0},       // fast: 6 cm a step
                                   {-0.6, 0.005, 0.364, 0.0}};    // fast, climbing
  for (std::size_t p = 0; p < paths.size(); ++p) {
    SCOPED_TRACE(p);
    const Path& path = paths[p];
    BankFixture a(level_bank(), dx), b(level_bank(), dx), c(level_bank(), dx);
    for (BankFixture* f : {&a, &b, &c}) {
      for (int k = 0; k < f->model.size(); ++k)
        f->state.current[k] = 1.0 - 0.364 * std::max(0.0, f->model.x_at(k));
      f->state.current_blocks.update(f->state.current);
    }
    double wa, wb;
    cutting_window(r, path.dxs > 0.0 ? 0.0 : M_PI, dx, wa, wb);
    double covered = 0.0, whole = 0.0;
    constexpr int kSteps = 40, kSamples = 12;
    auto centre = [&](int s, double& xc, double& zc) {
      xc = path.x0 + path.dxs * s;
      zc = 1.0 - path.z_of_x_slope * std::max(0.0, xc) - r + 0.01 + path.dz_extra * s;
    };
    for (int step = 0; step < kSteps; ++step) {
      double x1, z1;
      centre((step + 1) * kSamples, x1, z1);
      double xs[kSamples], zs[kSamples];  // the step's path for sweep_path: samples 1..12
      for (int j = 1; j <= kSamples; ++j) centre(step * kSamples + j, xs[j - 1], zs[j - 1]);
      sweep_path(c.model, c.state, r, xs, zs, kSamples, wa, wb);
      for (int j = 1; j < kSamples; ++j) {
        double xc, zc, lo, hi;
        centre(step * kSamples + j, xc, zc);
        sweep_rim(a.model, a.state, r, xc, zc, wa, wb);
        intermediate_window(r, xc, zc, x1, z1, wa, wb, dx, lo, hi);
        sweep_rim(b.model, b.state, r, xc, zc, lo, hi);
        covered += std::max(0.0, hi - lo);
        whole += wb - wa;
      }
      sweep_rim(a.model, a.state, r, x1, z1, wa, wb);
      sweep_rim(b.model, b.state, r, x1, z1, wa, wb);
    }
    int swept = 0;
    for (int k = 0; k < a.model.size(); ++k) {
      ASSERT_EQ(a.state.envelope[k], b.state.envelope[k]) << "x " << a.model.x_at(k);
      ASSERT_EQ(c.state.envelope[k], b.state.envelope[k]) << "sweep_path, x " << a.model.x_at(k);
      swept += std::isfinite(a.state.envelope[k]);
    }
    EXPECT_GT(swept, 20);  // the rims cut the bank along the path
    if (p == 0) {
      EXPECT_LT(covered, 0.2 * whole);
    }
  }
}

}  // namespace
}  // namespace egress
