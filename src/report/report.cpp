// Folder recognition and the report driver (see egress/report/report.hpp).
#include "egress/report/report.hpp"

#include <chrono>
#include <exception>
#include <ostream>

#include "common.hpp"
#include "study/support.hpp"

namespace egress::report {

namespace fs = std::filesystem;

FolderKind detect(const fs::path& dir) {
  const auto has = [&](const char* f) { return fs::exists(dir / f); };
  if (has("best.json") || has("evaluations.csv") || has("comparison.csv"))
    return FolderKind::optimisation;
  if (has("summary.csv") || has("summary.partial.csv") || has("journal.csv"))
    return FolderKind::study;
  if (has("summary.json") || has("history.csv")) return FolderKind::run;
  return FolderKind::unknown;
}

int make_report(const fs::path& dir, const fs::path& out_dir, std::ostream& log) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!fs::is_directory(dir)) {
    log << "egress-report: " << dir.generic_string() << ": not a folder\n";
    return kExitInvalid;
  }
  const FolderKind kind = detect(dir);
  if (kind == FolderKind::unknown) {
    log << "egress-report: " << dir.generic_string()
        << ": not an output folder of egress-sim (summary.json, history.csv), egress-study "
           "(summary.csv, "
           "journal.csv) or egress-optimize (best.json, evaluations.csv)\n";
    return kExitInvalid;
  }
  const fs::path out = out_dir.empty() ? dir : out_dir;
  const fs::path figs = out / "figures";
  std::vector<std::string> notes;
  std::string html;
  const char* what = kind == FolderKind::run     ? "run"
                     : kind == FolderKind::study ? "study"
                                                 : "optimisation";
  const auto cannot_write = [&](const std::string& path, const std::string& reason) {
    log << "egress-report: cannot write " << path << ": " << reason
        << "\n  (choose a folder you can write with --out DIR; exit code 3)\n";
    return kExitCannotWrite;
  };
  {
    std::error_code ec;
    fs::create_directories(figs, ec);
    if (ec || !fs::is_directory(figs)) {
      return cannot_write(figs.generic_string(), ec ? ec.message() : "not a folder");
    }
  }
  try {
    html = kind == FolderKind::run     ? run_report(dir, figs, notes)
           : kind == FolderKind::study ? study_report(dir, figs, notes)
                                       : optimisation_report(dir, figs, notes);
  } catch (const FigureWriteError& e) {
    return cannot_write(e.path, e.what());
  } catch (const std::exception& e) {
    log << "egress-report: " << dir.generic_string() << " (" << what << "): " << e.what() << "\n";
    return kExitInvalid;
  }
  try {
    study::write_atomically(out / "report.html", html);
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(out / "report.html.tmp", ec);
    return cannot_write((out / "report.html").generic_string(), e.what());
  }
  for (const std::string& n : notes) log << "egress-report: note: " << n << "\n";
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  log << "egress-report: " << what << " report in " << fmt(s, 3) << " s\n";
  log << "Report: " << (out / "report.html").generic_string() << " (figures in "
      << figs.generic_string() << "/)\n";
  return kExitOk;
}

}  // namespace egress::report
