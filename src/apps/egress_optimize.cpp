// egress-optimize DRIVER.json [--out DIR] [-j N] [--quiet]
// Searches the gear range and shift points that maximise egress success over a scenario set
// (docs/optimize.md). Exit codes: 0 done, 2 invalid file or arguments, 130 interrupted (best
// so far written), 1 internal error.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "egress/io/errors.hpp"
#include "egress/opt/problem.hpp"
#include "egress/opt/search.hpp"
#include "egress/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"egress-optimize: NLopt search for the driver strategy (gear range, shift points) "
               "that gets the vehicle out of the most scenarios",
               "egress-optimize"};
  app.footer("Exit codes: 0 done, 2 invalid driver file or arguments, 130 interrupted (best so "
             "far written), 1 internal error. See docs/optimize.md.");
  std::string file, out;
  egress::opt::OptimizeOptions options;
  app.add_option("DRIVER", file, "driver-search file (JSON, docs/optimize.md)")->required();
  app.add_option("--out", out, "output folder (default results/<name>/)");
  app.add_option("-j,--threads", options.threads, "threads (default: all cores, or OMP_NUM_THREADS)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--quiet", options.quiet, "no progress on stderr");
  app.add_option("--max-evaluations", options.max_evaluations,
                 "evaluation budget, replacing the file's algorithm.max_evaluations")
      ->check(CLI::PositiveNumber);
  app.set_version_flag("--version", std::string("egress-optimize ") + egress::kVersion + " (" +
                                        egress::kGitCommit + ")");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : egress::opt::kExitInvalid;
  }
  options.out = out;
  try {
    const egress::opt::Problem problem = egress::opt::load_problem(file);
    return egress::opt::optimize(problem, options, std::cerr);
  } catch (const egress::io::InputError& e) {
    std::cerr << "egress-optimize: invalid driver file:\n" << e.what() << "\n";
    return egress::opt::kExitInvalid;
  } catch (const std::exception& e) {
    std::cerr << "egress-optimize: internal error: " << e.what() << "\n";
    return egress::opt::kExitInternal;
  }
}
