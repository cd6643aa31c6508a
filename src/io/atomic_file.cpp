// Atomic file writes (see io/atomic_file.hpp).
#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

#include "egress/io/errors.hpp"

namespace egress::io {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(fs::path path) : path_(std::move(path)), tmp_(path_.string() + ".tmp") {
  out_.open(tmp_, std::ios::binary);
  if (!out_) {
    throw OutputError(path_.string(),
                      std::string("cannot create the file: ") + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  fs::remove(tmp_, ec);
}

void AtomicFile::commit() {
  out_.close();
  if (!out_) throw OutputError(path_.string(), "write failed (disk full?)");  // tmp removed by ~
  rename_into_place(tmp_, path_);
  committed_ = true;
}

void write_atomically(const fs::path& path, const std::string& text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

void rename_into_place(const fs::path& tmp, const fs::path& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw OutputError(path.string(), "cannot rename the finished file into place: " + ec.message());
  }
}

void make_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string(), "cannot create the folder: " + ec.message());
  if (!fs::is_directory(dir, ec)) throw OutputError(dir.string(), "exists and is not a folder");
}

}  // namespace egress::io
