// Stop flag, atomic writes, timestamps, value text (see study/support.hpp).
#include "study/support.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "egress/io/errors.hpp"
#include "io/number.hpp"

namespace egress::study {

namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_stop_signal(int) { g_stop.store(true); }

template <typename Json>
std::string text_of(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.template get<std::string>();
  if (v.is_boolean()) return v.template get<bool>() ? "true" : "false";
  if (v.is_number_integer()) {
    std::string s;
    if (v.is_number_unsigned()) {
      s = std::to_string(v.template get<unsigned long long>());
    } else {
      io::append_integer(s, v.template get<long long>());
    }
    return s;
  }
  if (v.is_number_float()) return io::format_double(v.template get<double>());
  if (v.is_object() && v.contains("name") && v["name"].is_string()) {
    return v["name"].template get<std::string>();
  }
  return v.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace

struct StopSignalGuard::Saved {
  struct sigaction old_int {
  }, old_term{};
};

StopSignalGuard::StopSignalGuard() : saved_(new Saved) {
  g_stop.store(false);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART | SA_RESETHAND;
  sigaction(SIGINT, &sa, &saved_->old_int);
  sigaction(SIGTERM, &sa, &saved_->old_term);
}

StopSignalGuard::~StopSignalGuard() {
  sigaction(SIGINT, &saved_->old_int, nullptr);
  sigaction(SIGTERM, &saved_->old_term, nullptr);
  delete saved_;
}

bool stop_requested() { return g_stop.load(std::memory_order_relaxed); }
void request_stop() { g_stop.store(true); }
void clear_stop_request() { g_stop.store(false); }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string file_label(const std::filesystem::path& path) {
  return path.lexically_normal().generic_string();
}

std::string read_file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string output_name_rule(const std::string& name) {
  if (name.empty() || name == "." || name == ".." ||
      name.find_first_of("/\\") != std::string::npos) {
    return "must be a non-empty name without \"/\" (it names the output folder)";
  }
  return "";
}

std::string shell_word(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_not_of(
                                       "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstu"
                                       "vwxyz0123456789_./-+=:,@%") == std::string::npos;
  if (plain) return s;
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string report_line(const std::string& report_program, const std::filesystem::path& dir) {
  std::string d = dir.generic_string();
  if (d.empty() || d.back() != '/') d += '/';
  return "Report: " + shell_word(report_program.empty() ? "egress-report" : report_program) + " " +
         shell_word(d);
}

std::ostream& null_stream() {
  static std::ostream discard(nullptr);  // no buffer: every write is dropped
  return discard;
}

std::string value_text(const nlohmann::json& v) { return text_of(v); }
std::string value_text(const nlohmann::ordered_json& v) { return text_of(v); }

}  // namespace egress::study
