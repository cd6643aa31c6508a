// egress-optimize DRIVER [--out DIR] [-j N] [--quiet] [--no-warnings] [--max-evaluations N]
//                        [--resume] [--scan K]
// Searches the gear range and shift points that maximise egress success over a scenario set
// (docs/optimize.md). Exit codes: 0 done, 2 invalid file or arguments, 3 an output file cannot
// be written, 130 interrupted (best so far written), 1 internal error.
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include "cli_common.hpp"
#include "design_warnings.hpp"
#include "egress/io/errors.hpp"
#include "egress/opt/problem.hpp"
#include "egress/opt/search.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "egress-optimize: NLopt search for the driver strategy (gears, shift points, the gear "
      "held on the bank, approach speed, throttle) with the highest egress probability",
      "egress-optimize"};
  app.footer(egress::apps::footer(
      "0 done, 2 invalid driver-search file or arguments, 3 an output file cannot "
      "be written, 130 interrupted (best so far written), 1 internal error.",
      "docs/optimize.md"));
  std::string file, out;
  egress::opt::OptimizeOptions options;
  app.add_option("DRIVER", file, "driver-search file (JSON, docs/optimize.md)")->required();
  app.add_option("--out", out, "output folder (default results/<name>/)");
  app.add_option("-j,--threads", options.threads,
                 "threads (default: all cores, or OMP_NUM_THREADS)")
      ->check(egress::apps::thread_count());
  app.add_flag(
      "--quiet", options.quiet,
      "print nothing but errors: no progress, results or warnings (implies --no-warnings)");
  bool no_warnings = false;
  app.add_flag("--no-warnings", no_warnings, "do not print plausibility warnings of the scenarios");
  app.add_option("--max-evaluations", options.max_evaluations,
                 "evaluation budget, replacing the file's algorithm.max_evaluations")
      ->check(egress::apps::positive_count());
  app.add_flag("--resume", options.resume,
               "continue an interrupted search from DIR/journal.csv (same outputs as one run)");
  app.add_option("--scan", options.scan_levels,
                 "instead of the NLopt search, evaluate a grid of K levels per searched "
                 "variable in every gear combination (an exhaustive check)")
      ->check(CLI::Range(1, 50));
  app.set_version_flag("--version", egress::apps::version_text("egress-optimize"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? egress::io::kExitOk : egress::io::kExitInvalidInput;
  }
  options.out = out;
  options.command_line = egress::apps::command_line(argc, argv);
  options.report_program = egress::apps::sibling_program(argv[0], "egress-report");
  no_warnings = no_warnings || options.quiet;  // --quiet: nothing but errors
  if (!no_warnings) egress::apps::warn_threads("egress-optimize", options.threads, std::cerr);
  try {
    egress::apps::refuse_other_program(file, egress::apps::FileKind::driver_search, argv[0]);
    const egress::opt::Problem problem = egress::opt::load_problem(file);
    if (!no_warnings)
      egress::apps::print_design_warnings(problem.scenario_design, "egress-optimize", std::cerr);
    const egress::opt::OptimizeStatus status = egress::opt::optimize(problem, options, std::cerr);
    return status == egress::opt::OptimizeStatus::complete ? egress::io::kExitOk
                                                           : egress::io::kExitInterrupted;
  } catch (const egress::io::InputError& e) {
    std::cerr << "egress-optimize: invalid input:\n" << e.what() << "\n";
    return egress::io::kExitInvalidInput;
  } catch (const egress::io::OutputError& e) {
    std::cerr << egress::io::cannot_write_message("egress-optimize", e.path(), e.reason()) << "\n";
    return egress::io::kExitCannotWrite;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << egress::io::cannot_write_message("egress-optimize", e.path1().string(),
                                                  e.code().message())
              << "\n";
    return egress::io::kExitCannotWrite;
  } catch (const std::exception& e) {
    std::cerr << "egress-optimize: internal error: " << e.what() << "\n";
    return egress::io::kExitInternalError;
  }
}
