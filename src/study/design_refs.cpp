// Reading what names factors in a design: zip groups and maps (design_loader.hpp).
#include <algorithm>

#include "design_loader.hpp"
#include "io/validate.hpp"
#include "study/support.hpp"

namespace egress::study::detail {

/// Index of the factor a reference names: its column name, its path as written, or its
/// pointer (a dotted reference is converted); -1 if none.
int Loader::find_factor(const std::string& ref) const {
  if (ref.empty()) return -1;
  for (std::size_t j = 0; j < design_.factors.size(); ++j) {
    if (design_.factors[j].column == ref || drafts_[j].path_text == ref ||
        design_.factors[j].pointer == ref) {
      return static_cast<int>(j);
    }
  }
  std::string error;
  if (const std::optional<std::string> pointer = to_pointer(ref, error)) {
    for (std::size_t j = 0; j < design_.factors.size(); ++j) {
      if (design_.factors[j].pointer == *pointer) return static_cast<int>(j);
    }
  }
  return -1;
}

/// `; did you mean "x"?` or `; factors: a, b, ...` after a reference that names no factor.
std::string Loader::factor_hint(const std::string& ref) const {
  std::string hint = io::did_you_mean(ref, factor_names());
  const std::string list = "; valid keys: ";
  if (hint.rfind(list, 0) == 0) hint = "; factors: " + hint.substr(list.size());
  return hint;
}

std::vector<std::string> Loader::factor_names() const {
  std::vector<std::string> names;
  for (const Factor& f : design_.factors) names.push_back(f.column);
  return names;
}

/// Reads a factor reference at `pointer`; -1 (with a problem) if it names no factor.
int Loader::read_ref(const json& ref, const std::string& pointer) {
  if (!ref.is_string()) {
    problems_.add(pointer, &ref, "must be a factor name or path (a string)");
    return -1;
  }
  const int j = find_factor(ref.get<std::string>());
  if (j < 0) {
    problems_.add(pointer, &ref,
                  "is not a factor's name or path" + factor_hint(ref.get<std::string>()));
  }
  return j;
}

void Loader::read_zip(const json& zip) {
  const DesignKind kind = design_.kind;
  if (kind != DesignKind::full_factorial && kind != DesignKind::uncertain &&
      kind != DesignKind::limit) {
    problems_.add("/zip", &zip,
                  "zip groups are for full_factorial, uncertain and limit designs only");
    return;
  }
  if (!zip.is_array()) {
    problems_.add("/zip", &zip, "must be an array of groups (arrays of factor names or paths)");
    return;
  }
  const std::size_t n = design_.factors.size();
  std::vector<int> group_of(n, -1);
  for (std::size_t g = 0; g < zip.size(); ++g) {
    const std::string gp = io::child_pointer("/zip", g);
    const json& group = zip[g];
    if (!group.is_array() || group.size() < 2) {
      problems_.add(gp, &group, "must be an array of at least 2 factor names or paths");
      continue;
    }
    std::vector<int> members;
    for (std::size_t k = 0; k < group.size(); ++k) {
      const std::string mp = io::child_pointer(gp, k);
      const int j = read_ref(group[k], mp);
      if (j < 0) continue;
      if (design_.factors[j].continuous) {
        problems_.add(
            mp, &group[k],
            "factor " + std::to_string(j) + " (" + design_.factors[j].column +
                ") is sampled or the limit factor: only factors with levels can be zipped");
        continue;
      }
      if (group_of[j] >= 0) {
        problems_.add(mp, &group[k],
                      "factor " + std::to_string(j) + " (" + design_.factors[j].column +
                          ") is already in zip group " + std::to_string(group_of[j]));
        continue;
      }
      group_of[j] = static_cast<int>(g);
      members.push_back(j);
    }
    for (int j : members) {
      if (!drafts_[j].ok || !drafts_[members[0]].ok) continue;  // levels not read
      const Factor& first = design_.factors[members[0]];
      const Factor& f = design_.factors[j];
      if (f.levels.size() != first.levels.size()) {
        problems_.add(gp, &group,
                      "factors of a zip group need equal level counts: factor " +
                          std::to_string(members[0]) + " (" + first.column + ") has " +
                          std::to_string(first.levels.size()) + ", factor " + std::to_string(j) +
                          " (" + f.column + ") has " + std::to_string(f.levels.size()));
        break;
      }
    }
    zip_groups_.push_back(std::move(members));
  }
  // Groups in the order of their first factor; every other factor is a group of its own.
  zip_group_of_ = group_of;
}

void Loader::build_groups() {
  const std::size_t n = design_.factors.size();
  std::vector<bool> done(zip_groups_.size(), false);
  for (std::size_t j = 0; j < n; ++j) {
    if (design_.factors[j].continuous) continue;  // sampled or the limit factor: no levels
    const int g = zip_group_of_.empty() ? -1 : zip_group_of_[j];
    if (g < 0) {
      design_.groups.push_back({static_cast<int>(j)});
    } else if (!done[g]) {
      std::vector<int> members = zip_groups_[g];
      std::sort(members.begin(), members.end());
      design_.groups.push_back(std::move(members));
      done[g] = true;
    }
  }
}

void Loader::read_maps(const json& maps) {
  if (!maps.is_array()) {
    problems_.add("/maps", &maps, "must be an array of [factor, factor] pairs");
    return;
  }
  for (std::size_t m = 0; m < maps.size(); ++m) {
    const std::string mp = io::child_pointer("/maps", m);
    const json& pair = maps[m];
    if (pair.is_object()) {
      read_map_object(pair, mp);
      continue;
    }
    if (!pair.is_array() || pair.size() != 2) {
      problems_.add(mp, &pair,
                    "must be a pair [factor, factor] of names or paths, or an object "
                    R"({"axes": [a, b], "facet": c, "where": {...}, "bins": n})");
      continue;
    }
    const int a = read_ref(pair[0], io::child_pointer(mp, 0));
    const int b = read_ref(pair[1], io::child_pointer(mp, 1));
    if (a < 0 || b < 0) continue;
    if (a == b) {
      problems_.add(mp, &pair, "must name two different factors");
      continue;
    }
    design_.maps.emplace_back(a, b);
    design_.map_options.emplace_back();
  }
}

void Loader::read_map_object(const json& entry, const std::string& mp) {
  io::ObjectReader r(entry, mp, problems_);
  const json* axes = r.require("axes");
  if (axes == nullptr) return;
  const std::string ap = r.pointer_to("axes");
  if (!axes->is_array() || axes->size() != 2) {
    problems_.add(ap, axes, "must be a pair [factor, factor] of names or paths");
    return;
  }
  const int a = read_ref((*axes)[0], io::child_pointer(ap, 0));
  const int b = read_ref((*axes)[1], io::child_pointer(ap, 1));
  MapOptions o;
  bool ok = a >= 0 && b >= 0;
  if (ok && a == b) {
    problems_.add(ap, axes, "must name two different factors");
    ok = false;
  }
  if (const json* facet = r.find("facet")) {
    o.facet = read_ref(*facet, r.pointer_to("facet"));
    if (o.facet >= 0 && (o.facet == a || o.facet == b)) {
      problems_.add(r.pointer_to("facet"), facet, "must be a third factor, not an axis");
      ok = false;
    }
    ok = ok && o.facet >= 0;
  }
  if (const json* where = r.find("where"))
    ok = read_map_where(*where, r.pointer_to("where"), o) && ok;
  o.bins = static_cast<int>(r.integer_or("bins", 0, io::IntRange::closed(0, 1000)));
  if (!ok) return;
  design_.maps.emplace_back(a, b);
  design_.map_options.push_back(std::move(o));
}

bool Loader::read_map_where(const json& where, const std::string& wp, MapOptions& o) {
  if (!where.is_object()) {
    problems_.add(wp, &where,
                  "must be an object {factor: level or [levels]} (levels as in summary.csv)");
    return false;
  }
  bool ok = true;
  for (auto it = where.begin(); it != where.end(); ++it) {
    const std::string kp = io::child_pointer(wp, it.key());
    const int j = find_factor(it.key());
    if (j < 0) {
      problems_.add(kp, &it.value(),
                    "\"" + it.key() + "\" is not a factor's name or path" + factor_hint(it.key()));
      ok = false;
      continue;
    }
    std::vector<std::string> levels;
    if (it.value().is_array()) {
      for (const json& v : it.value()) levels.push_back(value_text(v));
    } else {
      levels.push_back(value_text(it.value()));
    }
    if (levels.empty()) {
      problems_.add(kp, &it.value(), "must name at least one level");
      ok = false;
    }
    o.where.emplace_back(j, std::move(levels));
  }
  return ok;
}

}  // namespace egress::study::detail
