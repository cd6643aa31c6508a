// egress-sim RUN.json [--out DIR] [--set PATH=VALUE]...: one egress run.
// Exit codes: 0 run completed (any outcome), 2 invalid input or arguments, 1 internal error.
#include <CLI/CLI.hpp>
#include <exception>
#include <filesystem>
#include <iostream>

#include "egress/io/load.hpp"
#include "egress/io/output.hpp"
#include "egress/sim/simulate.hpp"
#include "egress/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"egress-sim: one wheeled-vehicle river egress (Jurkat 1974, EGRES3 model)"};
  std::string run_file, out_dir;
  std::vector<std::string> overrides;
  app.add_option("run", run_file, "run file (JSON)")->required();
  app.add_option("--out", out_dir, "output folder (default results/<run name>/)");
  app.add_option("--set", overrides, "PATH=VALUE: JSON Pointer into the resolved run, e.g. /bank/parametric/slope_deg=25")
      ->allow_extra_args(false);  // one PATH=VALUE per --set, so options may precede the run file
  app.set_version_flag("--version", std::string("egress-sim ") + egress::kVersion + " (" + egress::kGitCommit + ")");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    const egress::io::ResolvedRun resolved = [&] {
      egress::io::ResolvedRun r = egress::io::resolve_run_file(run_file);
      std::vector<egress::io::InputProblem> problems;
      for (const std::string& s : overrides) {
        try {
          egress::io::apply_override(r, s);
        } catch (const egress::io::InputError& e) {
          problems.insert(problems.end(), e.problems().begin(), e.problems().end());
        }
      }
      if (!problems.empty()) throw egress::io::InputError(problems);
      return r;
    }();
    const egress::RunInputs inputs = egress::io::parse_run(resolved);
    const egress::RunResult result = egress::simulate(inputs);
    const std::filesystem::path dir = out_dir.empty() ? std::filesystem::path("results") / inputs.name : std::filesystem::path(out_dir);
    egress::io::write_run_outputs(dir, result, inputs, resolved.doc);
    std::cout << egress::io::summary_json(result, inputs).dump(2) << "\n";
    std::cerr << "egress-sim: " << egress::to_string(result.outcome) << "; outputs in " << dir.string() << "/\n";
    std::cerr << "Report: egress-report " << dir.string() << "/\n";
    return 0;
  } catch (const egress::io::InputError& e) {
    std::cerr << "egress-sim: invalid input:\n" << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "egress-sim: internal error: " << e.what() << "\n";
    return 1;
  }
}
