// Files written whole or not at all: every output of egress goes through NAME.tmp and is renamed
// into place when complete, so that a full disk or a kill leaves either the former file or the
// new one, never a truncated one. A failure is io::OutputError (path, reason), which every
// program turns into exit 3 with the --out hint (docs/formats.md, exit codes).
#pragma once

#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>

namespace egress::io {

/// One file written through path.tmp: write to stream(), then commit(); destroyed without a
/// commit (an exception on the way), the temporary file is removed and the former file kept.
class AtomicFile {
 public:
  /// Opens path.tmp; OutputError if it cannot be created.
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  void write(const std::string& text) { out_ << text; }
  /// Closes the temporary file and renames it into place; OutputError if a write failed (a full
  /// disk) or the rename does.
  void commit();

 private:
  std::filesystem::path path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// `text` into `path` through an AtomicFile.
void write_atomically(const std::filesystem::path& path, const std::string& text);

/// For a file another library wrote whole into `tmp` (the report's PLplot figures): renames it
/// to `path`, removing `tmp` and throwing OutputError if that fails.
void rename_into_place(const std::filesystem::path& tmp, const std::filesystem::path& path);

/// Creates `dir` (and its parents); OutputError if it cannot be created or is not a folder.
void make_folder(const std::filesystem::path& dir);

}  // namespace egress::io
