#include "sim/history_recorder.hpp"

#include <algorithm>

namespace egress {

HistoryRow make_history_row(double t, const double* y, const DiscreteState& disc,
                            const Diagnostics& d, const Vehicle& v, const StateLayout& L) {
  HistoryRow row;
  row.t = t;
  row.x = y[StateLayout::x];
  row.z = y[StateLayout::z];
  row.pitch = y[StateLayout::theta];
  row.u = y[StateLayout::u];
  row.w = y[StateLayout::w];
  row.pitch_rate = y[StateLayout::q];
  row.wheel_speed = y[StateLayout::qw];
  row.gear = disc.gear;
  row.engine_speed = d.engine_speed;
  row.wheel_torque = d.wheel_torque;
  row.body_buoyancy = d.body_buoyancy;
  row.axles.resize(v.axles.size());
  for (std::size_t i = 0; i < v.axles.size(); ++i) {
    const AxleForces& a = d.axles[i];
    AxleSample& s = row.axles[i];
    const double n = v.axles[i].wheel.count;
    s.x = a.x;
    s.z = a.z;
    s.suspension_z = y[L.zi(static_cast<int>(i))];
    s.sinkage = a.soil.contact ? a.soil.sinkage : 0.0;
    s.slip = a.soil.contact ? a.soil.slip : 0.0;
    s.normal_force = n * a.soil.normal_force;
    s.thrust = n * a.soil.thrust;
    s.spin_drag = a.spin_drag;
    s.buoyancy = a.buoyancy;
  }
  return row;
}

HistoryRecorder::HistoryRecorder(const VehicleModel& model, double output_interval,
                                 double time_limit, std::vector<HistoryRow>& rows)
    : model_(model), dt_(output_interval), rows_(rows), y_(model.layout().size()) {
  diag_.axles.resize(model.layout().n_axles);
  rows_.reserve(static_cast<std::size_t>(time_limit / output_interval) + 2);
}

void HistoryRecorder::start(const double* y0, const DiscreteState& disc, const Probe& probe) {
  probe(y0, diag_);
  rows_.push_back(make_history_row(0.0, y0, disc, diag_, model_.inputs().vehicle, model_.layout()));
  next_ = 1;
}

void HistoryRecorder::step(double t0, double t1, const DiscreteState& disc, const Dense& dense,
                           const Probe& probe) {
  const double h = t1 - t0;
  while (next_ * dt_ <= t1 + 1e-12 * dt_) {
    const double tr = next_ * dt_;
    const double theta = std::min(1.0, std::max(0.0, (tr - t0) / h));
    dense(theta, y_.data());
    probe(y_.data(), diag_);
    rows_.push_back(
        make_history_row(tr, y_.data(), disc, diag_, model_.inputs().vehicle, model_.layout()));
    ++next_;
  }
}

void HistoryRecorder::finish(double t, const double* y, const DiscreteState& disc,
                             const Probe& probe) {
  if (!rows_.empty() && rows_.back().t >= t) return;
  probe(y, diag_);
  rows_.push_back(make_history_row(t, y, disc, diag_, model_.inputs().vehicle, model_.layout()));
}

}  // namespace egress
