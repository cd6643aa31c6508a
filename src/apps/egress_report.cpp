// egress-report DIR [--out DIR2]: report.html and figures/ for an output folder of egress-sim,
// egress-study or egress-optimize (docs/report.md). Exit codes: 0 written, 2 not an output
// folder or nothing usable in it, 3 report or figure cannot be written, 1 internal error.
#include <exception>
#include <iostream>
#include <string>

#include "cli_common.hpp"
#include "egress/report/report.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "egress-report: pictures and a self-contained HTML page from an output folder of "
      "egress-sim, egress-study or egress-optimize",
      "egress-report"};
  app.footer(egress::apps::footer(
      "0 written (DIR2/report.html, DIR2/figures/*.svg, *.png), 2 not an output "
      "folder, 3 the report or a figure cannot be written, 1 internal error.",
      "docs/report.md"));
  std::string dir, out;
  app.add_option("DIR", dir, "output folder of egress-sim, egress-study or egress-optimize")
      ->required();
  app.add_option("--out", out, "folder for report.html and figures/ (default DIR itself)");
  app.set_version_flag("--version", egress::apps::version_text("egress-report"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? egress::io::kExitOk : egress::io::kExitInvalidInput;
  }
  namespace io = egress::io;
  try {
    egress::report::make_report(dir, out, std::cerr);
    return io::kExitOk;
  } catch (const io::InputError& e) {
    std::cerr << "egress-report: " << e.what() << "\n";
    return io::kExitInvalidInput;
  } catch (const io::OutputError& e) {
    std::cerr << io::cannot_write_message("egress-report", e.path(), e.reason()) << "\n";
    return io::kExitCannotWrite;
  } catch (const std::exception& e) {
    std::cerr << "egress-report: internal error: " << e.what() << "\n";
    return io::kExitInternalError;
  }
}
