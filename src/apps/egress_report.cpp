// egress-report DIR: report.html and figures/ for an output folder of egress-sim, egress-study or
// egress-optimize (docs/report.md). Exit codes: 0 written, 2 not an output folder or nothing
// usable in it, 1 internal error.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "egress/report/report.hpp"
#include "egress/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"egress-report: pictures and a self-contained HTML page from an output folder of "
               "egress-sim, egress-study or egress-optimize",
               "egress-report"};
  app.footer("Writes DIR/report.html and DIR/figures/*.svg, *.png. Exit codes: 0 written, 2 not an "
             "output folder, 1 internal error. See docs/report.md.");
  std::string dir;
  app.add_option("DIR", dir, "output folder")->required();
  app.set_version_flag("--version", std::string("egress-report ") + egress::kVersion + " (" + egress::kGitCommit + ")");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : egress::report::kExitInvalid;
  }
  try {
    return egress::report::make_report(dir, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "egress-report: internal error: " << e.what() << "\n";
    return egress::report::kExitInternal;
  }
}
