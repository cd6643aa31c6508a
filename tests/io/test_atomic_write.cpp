// io::write_atomically and io::AtomicFile, the one way every output of egress is written: a
// failed write leaves neither the file nor its temporary, and says which path could not be
// written (the programs map io::OutputError to exit 3).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "egress/io/errors.hpp"
#include "io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

TEST(AtomicWrite, WritesTheWholeFile) {
  const fs::path dir = egress::test::fresh_test_dir("egress_atomic_");
  egress::io::write_atomically(dir / "a.txt", "hello\n");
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
    egress::io::write_atomically(dir / "manifest.json", "{}\n");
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
  EXPECT_THROW(egress::io::write_atomically(dir / "summary.csv", std::string(1 << 16, 'x')),
               egress::io::OutputError);
  EXPECT_FALSE(fs::exists(dir / "summary.csv"));
  EXPECT_FALSE(fs::is_symlink(dir / "summary.csv.tmp"));
  fs::remove_all(dir);
}

// An AtomicFile destroyed without its commit (an exception on the way) keeps the former file
// as it was and leaves no temporary.
TEST(AtomicWrite, AnUncommittedFileKeepsTheFormerOne) {
  const fs::path dir = egress::test::fresh_test_dir("egress_atomic_");
  egress::io::write_atomically(dir / "a.txt", "former\n");
  {
    egress::io::AtomicFile f(dir / "a.txt");
    f.write("half of the new one");
  }
  std::ifstream in(dir / "a.txt");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "former");
  EXPECT_FALSE(fs::exists(dir / "a.txt.tmp"));
  fs::remove_all(dir);
}

// A file another library wrote (the report's figures): renamed into place, or an OutputError
// naming the destination with the temporary removed.
TEST(AtomicWrite, RenameIntoPlaceNamesTheDestination) {
  const fs::path dir = egress::test::fresh_test_dir("egress_atomic_");
  std::ofstream(dir / "fig.svg.tmp") << "<svg/>";
  egress::io::rename_into_place(dir / "fig.svg.tmp", dir / "fig.svg");
  EXPECT_TRUE(fs::exists(dir / "fig.svg"));
  std::ofstream(dir / "b.svg.tmp") << "<svg/>";
  fs::create_directories(dir / "b.svg" / "inside");  // a folder in the way
  try {
    egress::io::rename_into_place(dir / "b.svg.tmp", dir / "b.svg");
    FAIL() << "no error";
  } catch (const egress::io::OutputError& e) {
    EXPECT_EQ(e.path(), (dir / "b.svg").string());
  }
  EXPECT_FALSE(fs::exists(dir / "b.svg.tmp"));
  fs::remove_all(dir);
}
