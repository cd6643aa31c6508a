// Small helpers shared by the test executables: file text, shell quoting, output lines, CSV
// records, and a fresh temporary folder per test (per process too: ctest runs each test in its
// own process, several at once).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "study/csv.hpp"

namespace egress::test {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

/// The string as one single-quoted shell word.
inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
inline std::string quote(const char* s) { return quote(std::string(s)); }
inline std::string quote(const std::filesystem::path& p) { return quote(p.string()); }

inline long count_lines(const std::filesystem::path& p) {
  const std::string t = read_text(p);
  return static_cast<long>(std::count(t.begin(), t.end(), '\n'));
}

/// The last non-empty line of a program's output.
inline std::string last_line(const std::string& text) {
  std::string t = text;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  const std::size_t nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

/// Every record of a CSV file (RFC 4180, egress::study::CsvReader); a torn last record fails.
/// (Inline: only the test executables that call it need the study library.)
inline std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  egress::study::CsvReader reader(in);
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> f;
  while (reader.next(f)) rows.push_back(f);
  EXPECT_FALSE(reader.torn()) << p;
  return rows;
}

/// An empty folder for the running test: <tmp>/<prefix><test name>_<pid>.
inline std::filesystem::path fresh_test_dir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  (prefix + info->name() + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace egress::test
