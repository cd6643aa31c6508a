// Takes the address of the optimiser's and the report's entry points, so that the linker pulls
// their object files out of the static libraries and must resolve what they use (NLopt, OpenMP,
// PLplot) through the installed egress::opt and egress::report.
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "egress/opt/search.hpp"
#include "egress/report/report.hpp"

int main() {
  auto* volatile optimize = &egress::opt::optimize;
  void (*volatile make_report)(const std::filesystem::path&, const std::filesystem::path&,
                               std::ostream&) = &egress::report::make_report;
  if (optimize == nullptr || make_report == nullptr) return 1;
  std::puts("egress::opt and egress::report linked");
  return 0;
}
