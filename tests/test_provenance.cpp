// Provenance (core/provenance.hpp) and its JSON form (app/provenance_json.hpp). The reference is
// nlohmann::json itself: the same braced lists must give the same trees, so that sidecars and
// reports keep their bytes now that the core builds Provenance instead of JSON.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinerr/app/provenance_json.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/provenance.hpp"

namespace {

using kinerr::Provenance;
using kinerr::provenance_from_json;
using kinerr::provenance_to_json;
using nlohmann::json;

// The braced lists the describe() bodies use, written once for each type.
#define SAME_TREE(...)                                                           \
  do {                                                                           \
    const Provenance p __VA_ARGS__;                                              \
    const json j __VA_ARGS__;                                                    \
    EXPECT_EQ(provenance_to_json(p).dump(2), j.dump(2)) << j.dump();             \
    EXPECT_EQ(provenance_from_json(j), provenance_to_json(p).get<Provenance>()); \
  } while (0)

TEST(Provenance, BracedListsBuildTheTreesNlohmannJsonBuilds) {
  SAME_TREE({{"family", "wrapped_normal"}, {"stddev_rad", 0.25}});
  SAME_TREE({{"base", {1.0, 2.0, 0.5}}, {"joints", {{{"length", 1}}}}});
  SAME_TREE({1, 2, 3});
  SAME_TREE({{"a", 1}, {"b", {{"c", true}, {"d", "text"}}}});
  SAME_TREE({{"covariance", {{1.0, 0.5}, {0.5, 2.0}}}});  // a matrix is not a record
  SAME_TREE({"a", "b"});                                  // top level: an array of two strings
  SAME_TREE({{"a", "b"}, {"c", "d"}});                    // two pairs: a record
  SAME_TREE({{"x", 1}, {"x", 2}});                        // equal keys: the first wins
  SAME_TREE({{"x", 1}, 2});                               // not all pairs: an array
  SAME_TREE({{"nested", {{"unsigned", std::size_t{3}}, {"null", nullptr}}}});
}

TEST(Provenance, NumbersKeepTheirKind) {
  const Provenance p{{"int", 7},
                     {"negative", -3},
                     {"size", std::size_t{5}},
                     {"big", std::numeric_limits<std::uint64_t>::max()},
                     {"double", 7.0},
                     {"flag", false}};
  const json j = provenance_to_json(p);
  EXPECT_TRUE(j["int"].is_number_integer());
  EXPECT_FALSE(j["int"].is_number_unsigned());
  EXPECT_EQ(j["negative"].get<int>(), -3);
  EXPECT_TRUE(j["size"].is_number_unsigned());
  EXPECT_EQ(j["big"].get<std::uint64_t>(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_TRUE(j["double"].is_number_float());
  EXPECT_EQ(j["double"].dump(), "7.0");  // a double stays a double in the file
  EXPECT_TRUE(j["flag"].is_boolean());
  EXPECT_EQ(p["int"].kind(), Provenance::Kind::integer);
  EXPECT_EQ(p["size"].kind(), Provenance::Kind::unsigned_integer);
  EXPECT_EQ(p["double"].kind(), Provenance::Kind::real);
  EXPECT_EQ(p["int"].get<double>(), 7.0);  // numbers convert on request
  EXPECT_EQ(p["double"].get<int>(), 7);
  EXPECT_EQ(provenance_to_json(provenance_from_json(j)), j);  // JSON records come back sorted
}

TEST(Provenance, EditsFollowNlohmannJson) {
  Provenance p;
  json j;
  p["steps"].push_back({{"p_max", 10.0}});
  j["steps"].push_back({{"p_max", 10.0}});
  p["steps"].push_back(3);
  j["steps"].push_back(3);
  p["frame"] = "tool";
  j["frame"] = "tool";
  p["frame"] = "base";  // assignment replaces
  j["frame"] = "base";
  Provenance extra{{"frame", "tool"}, {"chain", {{"links", 3}}}};
  p.update(extra);
  j.update(provenance_to_json(extra));
  EXPECT_EQ(provenance_to_json(p), j);
  EXPECT_EQ(p.erase("chain"), 1u);
  EXPECT_EQ(p.erase("chain"), 0u);
  EXPECT_FALSE(p.contains("chain"));
  EXPECT_TRUE(p.contains("steps"));
  EXPECT_EQ(p["steps"].size(), 2u);
  std::size_t first = 0;  // a variable: a literal 0 would also read as a null string
  EXPECT_EQ(p["steps"][first]["p_max"].get<double>(), 10.0);
  const std::vector<double> nodes{0.5, 1.5};
  p["nodes"] = nodes;
  EXPECT_EQ(provenance_to_json(p)["nodes"], json(nodes));
}

TEST(Provenance, WrongKindsAndMissingFieldsThrow) {
  const Provenance record{{"a", 1}};
  EXPECT_THROW(record["missing"], std::out_of_range);
  std::size_t first = 0;
  EXPECT_THROW(record[first], std::out_of_range);
  EXPECT_THROW(record["a"].get<std::string>(), std::logic_error);
  EXPECT_THROW(record["a"].get<bool>(), std::logic_error);
  Provenance number = 2.5;
  EXPECT_THROW(number["field"], std::logic_error);
  EXPECT_THROW(number.push_back(1), std::logic_error);
  EXPECT_THROW(number.update(record), std::logic_error);
  EXPECT_THROW(provenance_from_json(json::binary({1, 2})), kinerr::InvalidInput);
}

TEST(Provenance, DumpIsCompactInInsertionOrder) {
  const Provenance p{{"z", 1}, {"a", {0.1, true, nullptr}}, {"s", "q\"uote"}};
  EXPECT_EQ(p.dump(), R"({"z":1,"a":[0.1,true,null],"s":"q\"uote"})");
  EXPECT_EQ(Provenance(std::numeric_limits<double>::quiet_NaN()).dump(), "nan");
  EXPECT_EQ(Provenance(-std::numeric_limits<double>::infinity()).dump(), "-inf");
}

}  // namespace
