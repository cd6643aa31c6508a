// study::write_atomically: a failed write leaves neither the file nor its temporary, and says
// which path could not be written (the programs map io::OutputError to exit 3).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "egress/io/errors.hpp"
#include "study/support.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

TEST(AtomicWrite, WritesTheWholeFile) {
  const fs::path dir = egress::test::fresh_test_dir("egress_atomic_");
  egress::study::write_atomically(dir / "a.txt", "hello\n");
  std::ifstream in(dir / "a.txt");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "hello");
  EXPECT_FALSE(fs::exists(dir / "a.txt.tmp"));
  fs::remove_all(dir);
}

// The rename cannot replace a folder: the write fails after the temporary was written, as a
// full disk fails after the open. Nothing is left behind and the error names the path.
TEST(AtomicWrite, AFailedWriteLeavesNoTemporary) {
  const fs::path dir = egress::test::fresh_test_dir("egress_atomic_");
  fs::create_directories(dir / "manifest.json" / "inside");
  try {
    egress::study::write_atomically(dir / "manifest.json", "{}\n");
    FAIL() << "no error";
  } catch (const egress::io::OutputError& e) {
    EXPECT_EQ(e.path(), (dir / "manifest.json").string());
  }
  EXPECT_FALSE(fs::exists(dir / "manifest.json.tmp"));
  fs::remove_all(dir);
}

// /dev/full accepts the open and fails the write: the disk-full case itself.
TEST(AtomicWrite, DiskFullIsAnOutputError) {
  ASSERT_TRUE(fs::exists("/dev/full")) << "the Linux full device is needed for this test";
  // The temporary is path + ".tmp": a path whose temporary is /dev/full cannot be made, so the
  // stream is written to /dev/full directly through a symbolic link named like the temporary.
  const fs::path dir = egress::test::fresh_test_dir("egress_atomic_");
  fs::create_symlink("/dev/full", dir / "summary.csv.tmp");
  EXPECT_THROW(egress::study::write_atomically(dir / "summary.csv", std::string(1 << 16, 'x')),
               egress::io::OutputError);
  EXPECT_FALSE(fs::exists(dir / "summary.csv"));
  EXPECT_FALSE(fs::is_symlink(dir / "summary.csv.tmp"));
  fs::remove_all(dir);
}
