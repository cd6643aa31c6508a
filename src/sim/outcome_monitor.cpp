#include "sim/outcome_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "format.hpp"

namespace egress {
namespace {

constexpr double kRadToDeg = 57.29577951308232;
constexpr int kStuckSamples = 32;  // stuck test resolution: window / 32

// Bank-frame corners of a body box (eq. 29).
void box_corners(const BodyBox& b, const BodyPose& pose, double* cx, double* cz) {
  const double px[4] = {b.x_front, b.x_rear, b.x_rear, b.x_front};
  const double pz[4] = {b.z_bottom, b.z_bottom, b.z_top, b.z_top};
  for (int j = 0; j < 4; ++j) {
    cx[j] = pose.bank_x(px[j], pz[j]);
    cz[j] = pose.bank_z(px[j], pz[j]);
  }
}

}  // namespace

std::string flooded_reason(double fording_depth, double water, int axle, double at_x) {
  return fmt("the water reached the fording depth %.3f m: %.3f m deep", fording_depth, water) +
         fmt(" under axle %.0f at x = %.2f m", axle + 1.0, at_x);
}

double rearmost_x(const Vehicle& v, const StateLayout& L, const double* y) {
  const BodyPose pose = BodyPose::of(y);
  double x = 1e300;
  for (std::size_t i = 0; i < v.axles.size(); ++i) {
    const double xc = pose.bank_x(v.axles[i].x, y[L.zi(static_cast<int>(i))]);
    x = std::min(x, xc - v.axles[i].wheel.radius);
  }
  for (const BodyBox& b : v.boxes) {
    double cx[4], cz[4];
    box_corners(b, pose, cx, cz);
    x = std::min(x, *std::min_element(cx, cx + 4));
  }
  return x;
}

double water_under_wheels(const Vehicle& v, const StateLayout& L, const BankModel& model,
                          const double* y, int& axle, double& at_x) {
  const BodyPose pose = BodyPose::of(y);
  double deepest = -1e300;
  for (std::size_t i = 0; i < v.axles.size(); ++i) {
    const double xc = pose.bank_x(v.axles[i].x, y[L.zi(static_cast<int>(i))]);
    const double depth = model.original_z(xc);
    if (depth > deepest) {
      deepest = depth;
      axle = static_cast<int>(i);
      at_x = xc;
    }
  }
  return deepest;
}

double body_penetration(const Vehicle& v, const BankModel& model, const BankState& bank,
                        const double* y, double& at_x, int& box_index, double floor) {
  constexpr int B = ProfileRef::kBlock;
  double worst = -1e300;
  const int stride = std::max(1, static_cast<int>(std::lround(0.05 / model.dx())));
  const BodyPose pose = BodyPose::of(y);
  const int last = model.size() - 1;
  for (std::size_t b = 0; b < v.boxes.size(); ++b) {
    double cx[4], cz[4];
    box_corners(v.boxes[b], pose, cx, cz);
    // The box's lowest point on the vertical through x (largest z'), from its edges: x ranges
    // and slopes taken once.
    double ex0[4], ex1[4], ez0[4], eslope[4];
    for (int j = 0; j < 4; ++j) {
      const int k = (j + 1) % 4;
      ex0[j] = std::min(cx[j], cx[k]);
      ex1[j] = std::max(cx[j], cx[k]);
      const bool flat = !(ex1[j] > ex0[j]);  // vertical: its lower end
      eslope[j] = flat ? 0.0 : (cz[k] - cz[j]) / (cx[k] - cx[j]);
      ez0[j] = flat ? std::max(cz[j], cz[k]) : cz[j] - eslope[j] * cx[j];
    }
    auto lowest = [&](double x) {
      double low = -1e300;
      for (int j = 0; j < 4; ++j)
        if (x >= ex0[j] && x <= ex1[j]) low = std::max(low, ez0[j] + eslope[j] * x);
      return low;
    };
    auto probe = [&](double x, double bank_z) {
      const double low = lowest(x);
      if (low < -1e299) return;
      const double pen = low - bank_z;
      if (pen > worst) {
        worst = pen;
        at_x = x;
        box_index = static_cast<int>(b);
      }
    };
    // The lowest point over [xa, xb]: that function is concave (the box is convex), so its
    // largest value on an interval is at the x of the lowest corner, or the interval's end
    // nearest to it.
    const int j_low = static_cast<int>(std::max_element(cz, cz + 4) - cz);
    auto lowest_over = [&](double xa, double xb) { return lowest(std::clamp(cx[j_low], xa, xb)); };
    // Blocks b0..b1 (clamped to the grid) whose highest bank point (their bound, which covers
    // the curve too) lies more than `floor` below the box over their x range (with the cells
    // either side) cannot hold a penetration above `floor`: their samples are passed over.
    auto blocks_may_exceed = [&](int b0, int b1) {
      b0 = std::clamp(b0, 0, last / B);
      b1 = std::clamp(b1, b0, last / B);
      double high = bank.current_blocks.min[b0];
      for (int blk = b0 + 1; blk <= b1; ++blk) high = std::min(high, bank.current_blocks.min[blk]);
      const double xa = model.x_at(std::clamp(b0 * B - 1, 0, last));
      const double xb = model.x_at(std::clamp((b1 + 1) * B, 0, last));
      return lowest_over(xa, xb) - high > floor;
    };
    auto block_of = [&](int k) { return std::clamp(k, 0, last) / B; };
    const double xa = *std::min_element(cx, cx + 4), xb = *std::max_element(cx, cx + 4);
    int lo = 0, hi = -1;
    model.index_range(xa, xb, lo, hi);
    // The whole box first, then its corners (each in the cell of grid points k_lo - 1, k_lo),
    // then the grid samples by chunks of kChunk blocks and by blocks.
    if (!blocks_may_exceed(block_of(lo - 1), block_of(hi + 1))) continue;
    for (int j = 0; j < 4; ++j) {
      int k_lo = 0, k_hi = -1;
      model.index_range(cx[j], cx[j], k_lo, k_hi);
      if (blocks_may_exceed(block_of(k_lo - 1), block_of(k_lo)))
        probe(cx[j], bank.current_z(model, cx[j]));
    }
    constexpr int kChunk = 4;
    // To the first stride point at or after grid index `next`.
    auto skip_to = [&](int k, int next) { return k + ((next - k + stride - 1) / stride) * stride; };
    for (int k = lo; k <= hi;) {
      const int blk = k / B;
      if (blk % kChunk == 0 || k == lo) {
        const int chunk_next = (blk / kChunk + 1) * kChunk * B;  // first point of the next chunk
        if (!blocks_may_exceed(blk, blk + kChunk - 1)) {
          k = skip_to(k, chunk_next);
          continue;
        }
      }
      const int k_next = (blk + 1) * B;
      if (!blocks_may_exceed(blk, blk)) {
        k = skip_to(k, k_next);
        continue;
      }
      for (; k <= hi && k < k_next; k += stride) probe(model.x_at(k), bank.current[k]);
    }
  }
  return worst;
}

double body_penetration_bound(const Vehicle& v, const BankModel& model, const BankState& bank,
                              const double* y) {
  constexpr int B = ProfileRef::kBlock;
  double worst = -1e300;
  const BodyPose pose = BodyPose::of(y);
  for (const BodyBox& box : v.boxes) {
    double cx[4], cz[4];
    box_corners(box, pose, cx, cz);
    const double xa = *std::min_element(cx, cx + 4), xb = *std::max_element(cx, cx + 4);
    const double low = *std::max_element(cz, cz + 4);  // the lowest box point, z' down
    int lo = 0, hi = -1;
    model.index_range(xa, xb, lo, hi);
    // The blocks of lo - 1 and hi + 1 hold the cells of the range's ends; beyond the grid the
    // bank is level with its end values, which the end blocks hold.
    const int last = model.size() - 1;
    const int b_lo = std::clamp(lo - 1, 0, last) / B, b_hi = std::clamp(hi + 1, 0, last) / B;
    double high = bank.current_blocks.min[b_lo];  // the highest bank point, z' down
    for (int b = b_lo + 1; b <= b_hi; ++b) high = std::min(high, bank.current_blocks.min[b]);
    worst = std::max(worst, low - high);
  }
  return worst;
}

OutcomeMonitor::OutcomeMonitor(const RunInputs& inputs, const StateLayout& layout, double goal_x,
                               double x0)
    : in_(inputs),
      layout_(layout),
      goal_x_(goal_x),
      max_x_(x0),
      stuck_(kStuckSamples, inputs.outcome.stuck_window / kStuckSamples) {
  stuck_.record(0.0, x0);  // the start's position at instant 0
}

OutcomeMonitor::Verdict OutcomeMonitor::check(double t, const double* y, const BankModel& model,
                                              const BankState& bank) {
  const Vehicle& veh = in_.vehicle;
  const OutcomeRules& rules = in_.outcome;
  Verdict v;
  auto finish = [&](Outcome o, std::string why) {
    v.done = true;
    v.outcome = o;
    v.reason = std::move(why);
  };
  const double th = y[StateLayout::theta];
  const double x = y[StateLayout::x];
  max_x_ = std::max(max_x_, x);
  double pen_x = 0.0;
  int pen_box = 0;
  int wet_axle = 0;
  double wet_x = 0.0;
  const double ford = veh.fording_depth;  // infinite: no limit, nothing computed
  const double water =
      std::isfinite(ford) ? water_under_wheels(veh, layout_, model, y, wet_axle, wet_x) : -1e300;
  if (std::abs(th) > rules.pitch_limit) {
    finish(Outcome::capsized, fmt("pitch %.1f deg beyond the %.0f deg limit at t = %.2f s",
                                  th * kRadToDeg, rules.pitch_limit * kRadToDeg, t));
  } else if (water >= ford) {
    finish(Outcome::flooded,
           flooded_reason(ford, water, wet_axle, wet_x) + fmt(" at t = %.2f s", t));
  } else if (rearmost_x(veh, layout_, y) > goal_x_) {
    finish(Outcome::egressed,
           fmt("the whole vehicle passed the goal x = %.2f m at t = %.2f s", goal_x_, t));
  } else if (const double pen =
                 body_penetration_bound(veh, model, bank, y) > rules.body_clearance
                     ? body_penetration(veh, model, bank, y, pen_x, pen_box, rules.body_clearance)
                     : -1e300;
             pen > rules.body_clearance) {
    finish(Outcome::high_centred,
           fmt("body box %.0f is %.3f m into the bank at x = %.2f m", pen_box + 1.0, pen, pen_x) +
               fmt(" at t = %.2f s", t));
  } else if (max_x_ - x > rules.slide_back_distance) {
    finish(Outcome::slid_back, fmt("slid back %.2f m from the farthest x = %.2f m at t = %.2f s",
                                   max_x_ - x, max_x_, t));
  } else {
    stuck_.record(t, x);
    if (stuck_.full()) {
      const double progress = stuck_.progress();
      if (progress < rules.stuck_speed * rules.stuck_window)
        finish(Outcome::stuck, fmt("moved %.3f m in the last %.1f s (stuck below %.3f m/s)",
                                   progress, rules.stuck_window, rules.stuck_speed) +
                                   fmt(" at x = %.2f m, t = %.2f s", x, t));
    }
    if (!v.done && t >= in_.numerics.time_limit * (1.0 - 1e-12))
      finish(Outcome::timeout,
             fmt("time limit %.1f s reached at x = %.2f m", in_.numerics.time_limit, x));
  }
  return v;
}

}  // namespace egress
