// The JSON Schemas in docs/schemas/ name exactly the keys the loader accepts: for each object, a
// key far from every valid one gets the loader's "unknown key; valid keys: ..." list, which must
// equal the schema's properties (so a key added to the reader and not to the schema, or left in
// the schema after the reader dropped it, fails here).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "egress/io/load.hpp"

namespace egress::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = fs::path(EGRESS_SOURCE_DIR);

json read_schema(const std::string& name) {
  std::ifstream f(kSource / "docs/schemas" / name);
  return json::parse(f);
}

std::set<std::string> property_names(const json& schema_object) {
  std::set<std::string> keys;
  for (auto it = schema_object.at("properties").begin(); it != schema_object.at("properties").end();
       ++it)
    keys.insert(it.key());
  return keys;
}

/// The loader's valid keys of the object at `pointer` in the resolved default run (with `extra`
/// applied first), from its message about an unknown key far from every valid one.
std::set<std::string> loader_keys(const std::string& pointer, const json& extra = json::object()) {
  ResolvedRun run = resolve_run_file(kSource / "studies/run.json");
  for (auto it = extra.begin(); it != extra.end(); ++it)
    run.doc[json::json_pointer(it.key())] = it.value();
  const std::string bogus = "qqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqq";
  run.doc[json::json_pointer(pointer + "/" + bogus)] = 0;
  std::string rule;
  try {
    (void)parse_run(run);
  } catch (const InputError& e) {
    for (const InputProblem& p : e.problems())
      if (p.json_path.size() >= bogus.size() &&
          p.json_path.compare(p.json_path.size() - bogus.size(), bogus.size(), bogus) == 0)
        rule = p.rule;
  }
  std::set<std::string> keys;
  const std::string marker = "valid keys: ";
  const std::size_t at = rule.find(marker);
  EXPECT_NE(at, std::string::npos) << pointer << ": no valid-keys list in \"" << rule << "\"";
  if (at == std::string::npos) return keys;
  std::istringstream list(rule.substr(at + marker.size()));
  for (std::string k; std::getline(list, k, ',');) {
    k.erase(0, k.find_first_not_of(' '));
    keys.insert(k);
  }
  return keys;
}

void expect_same(const std::set<std::string>& schema, const std::set<std::string>& loader,
                 const std::string& what) {
  for (const std::string& k : loader)
    EXPECT_TRUE(schema.count(k)) << what << ": the loader accepts \"" << k
                                 << "\", the schema does not name it";
  for (const std::string& k : schema)
    EXPECT_TRUE(loader.count(k)) << what << ": the schema names \"" << k
                                 << "\", the loader refuses it";
}

TEST(Schemas, DriverSchemaNamesExactlyTheLoadersKeys) {
  const json driver = read_schema("driver.schema.json");
  expect_same(property_names(driver), loader_keys("/driver"), "driver");
  const json hold = json{{"gear", 1}, {"from_toe_m", 1.0}};
  expect_same(property_names(driver.at("$defs").at("hold_gear_on_bank")),
              loader_keys("/driver/hold_gear_on_bank", {{"/driver/hold_gear_on_bank", hold}}),
              "hold_gear_on_bank");
  expect_same(property_names(driver.at("$defs").at("slip_limit")),
              loader_keys("/driver/slip_limit", {{"/driver/slip_limit", json{{"target", 0.5}}}}),
              "slip_limit");
}

TEST(Schemas, VehicleDrivetrainSchemaNamesExactlyTheLoadersKeys) {
  const json vehicle = read_schema("vehicle.schema.json");
  expect_same(property_names(vehicle.at("$defs").at("drivetrain")),
              loader_keys("/vehicle/drivetrain"), "drivetrain");
}

TEST(Schemas, RunSchemaNamesExactlyTheLoadersKeys) {
  const json run = read_schema("run.schema.json");
  expect_same(property_names(run), loader_keys(""), "run");
  for (const char* part : {"initial", "simulation", "outcome"}) {
    expect_same(property_names(run.at("$defs").at(part)), loader_keys(std::string("/") + part),
                part);
  }
}

}  // namespace
}  // namespace egress::io
