// A design file's JSON text, with the place of a number nlohmann cannot hold (design_loader.hpp).
#include "design_loader.hpp"
#include "io/validate.hpp"

namespace egress::study::detail {

/// Tracks the JSON Pointer of the value being parsed, to name the place of a number out of the
/// range of a double (nlohmann reports it without a position).
class PathSax : public nlohmann::json_sax<json> {
 public:
  std::string where;  ///< pointer of the offending value, after parse_error
  std::string token;

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    push();
    frames_.push_back({false, 0, ""});
    return true;
  }
  bool key(string_t& k) override {
    frames_.back().key = k;
    return true;
  }
  bool end_object() override { return pop(); }
  bool start_array(std::size_t) override {
    push();
    frames_.push_back({true, 0, ""});
    return true;
  }
  bool end_array() override { return pop(); }
  bool parse_error(std::size_t, const std::string& last,
                   const nlohmann::detail::exception&) override {
    where = path(true);
    token = last;
    return false;
  }

 private:
  struct Frame {
    bool array;
    std::size_t index;
    std::string key;
  };
  std::string path(bool pending) const {
    std::string p;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      const bool last = i + 1 == frames_.size();
      if (f.array) {
        const std::size_t index = last && pending ? f.index : (f.index == 0 ? 0 : f.index - 1);
        p = io::child_pointer(p, index);
      } else {
        p = io::child_pointer(p, f.key);
      }
    }
    return p;
  }
  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  void push() { value(); }
  bool pop() {
    frames_.pop_back();
    return true;
  }
  std::vector<Frame> frames_;
};

json read_design_json(const fs::path& file, const std::string& label) {
  try {
    return io::read_json_file(file, label);
  } catch (const nlohmann::json::out_of_range&) {
    const std::string text = read_file_bytes(file);
    PathSax sax;
    (void)json::sax_parse(text, &sax);
    throw io::InputError(
        {{label, sax.where, sax.token, "a number out of the range of a double (about 1.8e308)"}});
  }
}

}  // namespace egress::study::detail
