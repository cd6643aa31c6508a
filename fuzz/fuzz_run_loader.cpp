// libFuzzer target: the run loader. Any bytes as a run file must give either a valid run or an
// io::InputError (exit 2 in egress-sim); any other exception, a crash, a leak or a sanitizer
// report is a finding. A valid run also goes through the vehicle sheet and the warnings
// (egress-sim --check), which must not fail on any valid input.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "egress/io/errors.hpp"
#include "egress/io/load.hpp"
#include "fuzz_common.hpp"
#include "io/sheet.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = egress::io;
  const std::filesystem::path file = egress::fuzz::scratch() / "run_input.json";
  egress::fuzz::write(file, data, size);
  try {
    io::ResolvedRun run = io::resolve_run_file(file);
    // The first line of the input, if it looks like one, is also tried as a --set.
    const std::string text(reinterpret_cast<const char*>(data), size);
    const std::size_t eol = text.find('\n');
    if (eol != std::string::npos && eol < 200 && text.find('=') < eol) {
      try {
        io::apply_override(run, text.substr(0, eol));
      } catch (const io::InputError&) {
      }
    }
    const egress::RunInputs inputs = io::parse_run(run);
    (void)io::sheet_text(run, inputs);
  } catch (const io::InputError&) {
  }
  return 0;
}
