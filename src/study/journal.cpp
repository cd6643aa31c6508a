// The study journal (see study/journal.hpp).
#include "study/journal.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include "egress/io/errors.hpp"

namespace egress::study {

namespace fs = std::filesystem;

namespace {
constexpr const char* kKeyMark = "egress-study journal v1";
}

std::string journal_key_line(const JournalKey& key) {
  return std::string(kKeyMark) + " design_hash=" + key.design_hash +
         " expanded_hash=" + key.expanded_hash + " shard=" + std::to_string(key.shard_index) + "/" +
         std::to_string(key.shard_count);
}

fs::path journal_key_path(const fs::path& journal) { return journal.parent_path() / "journal.key"; }

std::string key_value(const std::string& key_line, const std::string& name) {
  const std::string tag = " " + name + "=";
  const std::size_t at = key_line.find(tag);
  if (at == std::string::npos) return "";
  const std::size_t from = at + tag.size();
  const std::size_t to = key_line.find(' ', from);
  return key_line.substr(from, to == std::string::npos ? std::string::npos : to - from);
}

JournalWriter::JournalWriter(const fs::path& path, const JournalKey& key,
                             const std::vector<std::string>& columns)
    : path_(path) {
  {
    const fs::path key_path = journal_key_path(path);
    std::FILE* k = std::fopen(key_path.c_str(), "wb");
    const std::string line = journal_key_line(key) + "\n";
    const bool ok = k != nullptr && std::fwrite(line.data(), 1, line.size(), k) == line.size();
    const int err = errno;
    if (k != nullptr && std::fclose(k) != 0 && ok) {
      throw io::OutputError(key_path.string(),
                            std::string("cannot write: ") + std::strerror(errno));
    }
    if (!ok) {
      throw io::OutputError(key_path.string(), std::string("cannot write: ") + std::strerror(err));
    }
  }
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw io::OutputError(path.string(), std::string("cannot create: ") + std::strerror(errno));
  }
  buffer_.clear();
  append_record(buffer_, columns);
  put(buffer_);
}

JournalWriter::JournalWriter(const fs::path& path, std::uint64_t size) : path_(path) {
  std::error_code ec;
  fs::resize_file(path, size, ec);
  if (ec) throw std::runtime_error("cannot truncate " + path.string() + ": " + ec.message());
  file_ = std::fopen(path.c_str(), "ab");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
  }
}

JournalWriter::~JournalWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void JournalWriter::put(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0) {
    throw io::OutputError(path_.string(), std::string("cannot write: ") + std::strerror(errno));
  }
}

void JournalWriter::write(const std::vector<std::string>& fields) {
  buffer_.clear();
  append_record(buffer_, fields);
  put(buffer_);
}

JournalReader::JournalReader(const fs::path& path)
    : path_(path), in_(path, std::ios::binary), csv_(in_) {
  if (!in_) throw std::runtime_error("cannot open " + path.string());
  if (!csv_.next(columns_)) {
    throw std::runtime_error(path.string() + ": not an egress-study journal (no complete header)");
  }
  const std::string former = std::string("# ") + kKeyMark;
  if (columns_.size() == 1 && columns_[0].rfind(former, 0) == 0) {  // the former layout
    key_line_ = columns_[0].substr(2);
    ++record_;
    if (!csv_.next(columns_)) {
      throw std::runtime_error(path.string() +
                               ": not an egress-study journal (no complete header)");
    }
    return;
  }
  std::ifstream key(journal_key_path(path), std::ios::binary);
  if (key) std::getline(key, key_line_);
}

bool JournalReader::next(std::vector<std::string>& fields) {
  if (!csv_.next(fields)) return false;
  ++record_;
  if (fields.size() != columns_.size()) {
    throw std::runtime_error(path_.string() + ": record " + std::to_string(record_) + " has " +
                             std::to_string(fields.size()) + " fields, the header " +
                             std::to_string(columns_.size()));
  }
  return true;
}

}  // namespace egress::study
