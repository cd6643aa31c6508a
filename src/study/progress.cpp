// Study progress on the log stream (see study/progress.hpp).
#include "study/progress.hpp"

#include <cstdio>
#include <ostream>

#include "egress/sim/result.hpp"

namespace egress::study {

const std::array<std::string, kOutcomeCount>& outcome_names() {
  static const std::array<std::string, kOutcomeCount> names = [] {
    std::array<std::string, kOutcomeCount> n;
    const Outcome all[kOutcomeCount] = {
        Outcome::egressed,     Outcome::stuck,   Outcome::slid_back, Outcome::capsized,
        Outcome::high_centred, Outcome::flooded, Outcome::timeout,   Outcome::numerical_failure};
    for (int i = 0; i < kOutcomeCount; ++i) n[static_cast<std::size_t>(i)] = to_string(all[i]);
    return n;
  }();
  return names;
}

int outcome_index(const std::string& name) {
  const auto& names = outcome_names();
  for (int i = 0; i < kOutcomeCount; ++i) {
    if (names[static_cast<std::size_t>(i)] == name) return i;
  }
  return -1;
}

std::string format_counts(const OutcomeCounts& counts) {
  std::string out;
  for (int i = 0; i < kOutcomeCount; ++i) {
    const long c = counts[static_cast<std::size_t>(i)];
    if (c == 0) continue;
    if (!out.empty()) out += ", ";
    out += outcome_names()[static_cast<std::size_t>(i)] + " " + std::to_string(c);
  }
  return out.empty() ? "none" : out;
}

Progress::Progress(std::ostream& log, Mode mode, long total, long done)
    : log_(log),
      mode_(mode),
      total_(total),
      resumed_(done),
      done_(done),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

std::string Progress::line(const OutcomeCounts& counts) const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const long session = done_ - resumed_;
  const double rate = elapsed > 0.0 ? double(session) / elapsed : 0.0;
  char buf[160];
  const double pct = total_ > 0 ? 100.0 * double(done_) / double(total_) : 100.0;
  std::string eta = "?";
  if (rate > 0.0) {
    const long s = static_cast<long>(double(total_ - done_) / rate + 0.5);
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
    eta = buf;
  }
  std::snprintf(buf, sizeof buf, "%ld/%ld runs (%.1f %%), %.1f runs/s, ETA %s; ", done_, total_,
                pct, rate, eta.c_str());
  return std::string(buf) + format_counts(counts);
}

void Progress::update(const OutcomeCounts& counts) {
  ++done_;
  if (mode_ == Mode::quiet) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (mode_ == Mode::live && since >= 0.2) {
    const std::string l = line(counts);
    log_ << '\r' << l;
    if (l.size() < last_width_) log_ << std::string(last_width_ - l.size(), ' ');
    log_.flush();
    last_width_ = l.size();
    last_print_ = now;
  } else if (mode_ == Mode::periodic && since >= 5.0) {
    log_ << "egress-study: " << line(counts) << "\n";
    log_.flush();
    last_print_ = now;
  }
}

void Progress::finish(const OutcomeCounts& counts) {
  if (mode_ == Mode::quiet) return;
  const std::string l = line(counts);
  if (mode_ == Mode::live) {
    log_ << '\r' << l;
    if (l.size() < last_width_) log_ << std::string(last_width_ - l.size(), ' ');
    log_ << "\n";
  } else {
    log_ << "egress-study: " << l << "\n";
  }
  log_.flush();
}

}  // namespace egress::study
