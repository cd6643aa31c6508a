// Folder recognition and the report driver (see egress/report/report.hpp).
#include "egress/report/report.hpp"

#include <chrono>
#include <exception>
#include <ostream>

#include "common.hpp"
#include "io/atomic_file.hpp"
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

namespace {

[[noreturn]] void bad_folder(const fs::path& dir, const std::string& rule) {
  throw io::InputError({io::InputProblem{dir.generic_string(), "", "", rule}});
}

}  // namespace

void make_report(const fs::path& dir, const fs::path& out_dir, std::ostream& log) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!fs::is_directory(dir)) bad_folder(dir, "not a folder");
  const FolderKind kind = detect(dir);
  if (kind == FolderKind::unknown) {
    bad_folder(dir,
               "not an output folder of egress-sim (summary.json, history.csv), egress-study "
               "(summary.csv, journal.csv) or egress-optimize (best.json, evaluations.csv)");
  }
  const fs::path out = out_dir.empty() ? dir : out_dir;
  const fs::path figs = out / "figures";
  std::vector<std::string> notes;
  std::string html;
  const char* what = kind == FolderKind::run     ? "run"
                     : kind == FolderKind::study ? "study"
                                                 : "optimisation";
  {
    std::error_code ec;
    fs::create_directories(figs, ec);
    if (ec || !fs::is_directory(figs))
      throw io::OutputError(figs.generic_string(), ec ? ec.message() : "not a folder");
  }
  try {
    html = kind == FolderKind::run     ? run_report(dir, figs, notes)
           : kind == FolderKind::study ? study_report(dir, figs, notes)
                                       : optimisation_report(dir, figs, notes);
  } catch (const FigureWriteError& e) {
    throw io::OutputError(e.path, e.what());
  } catch (const io::OutputError&) {
    throw;  // a figure could not be put in place: exit 3, not a bad folder
  } catch (const std::exception& e) {
    bad_folder(dir, std::string("(") + what + " folder) " + e.what());
  }
  io::write_atomically(out / "report.html", html);  // OutputError (exit 3) if it cannot
  for (const std::string& n : notes) log << "egress-report: note: " << n << "\n";
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  log << "egress-report: " << what << " report in " << fmt(s, 3) << " s\n";
  log << "Report: " << (out / "report.html").generic_string() << " (figures in "
      << figs.generic_string() << "/)\n";
}

}  // namespace egress::report
