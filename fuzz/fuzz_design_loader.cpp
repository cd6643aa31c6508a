// libFuzzer target: the design loader (study::load_design). Any bytes as a design file must
// give a design or an io::InputError; anything else is a finding. A design that loads has the
// warnings of its first run computed (what egress-study prints before it runs).
#include <cstddef>
#include <cstdint>

#include "egress/io/errors.hpp"
#include "egress/study/design.hpp"
#include "fuzz_common.hpp"
#include "io/sheet.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = egress::io;
  const std::filesystem::path file = egress::fuzz::scratch() / "design_input.json";
  egress::fuzz::write(file, data, size);
  try {
    const egress::study::Design design = egress::study::load_design(file);
    if (egress::study::run_count(design) > 0) {
      const io::ResolvedRun run = egress::study::expand_run(design, 0);
      const egress::RunInputs inputs = io::parse_run(run);
      (void)io::warning_lines(run, inputs);
    }
  } catch (const io::InputError&) {
  }
  return 0;
}
