// Shared by the fuzz targets: a scratch folder in which the bundled input files (studies/*)
// are visible by their usual relative names, so that a mutated file reference often names a
// real vehicle, bank, soil or driver and the fuzzer reaches the validators behind them.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace egress::fuzz {

inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    const fs::path d = fs::temp_directory_path() / ("egress_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::path(EGRESS_SOURCE_DIR) / "studies")) {
      fs::create_symlink(e.path(), d / e.path().filename(), ec);
    }
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(fs::temp_directory_path() / ("egress_fuzz_" + std::to_string(::getpid())),
                     ignored);
    });
    return d;
  }();
  return dir;
}

inline void write(const std::filesystem::path& p, const unsigned char* data, std::size_t size) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace egress::fuzz
