#pragma once
// The one place where Provenance (core/provenance.hpp) meets JSON. Kinds map one to one (signed
// and unsigned integers, doubles, booleans, strings, arrays, records), so sidecars and reports
// written through nlohmann::json (which sorts record keys) are the same bytes as before the core
// stopped using JSON. The two ADL hooks let nlohmann::json take a Provenance directly:
//   report["chain"] = chain.describe();
#include <nlohmann/json.hpp>

#include "kinerr/core/provenance.hpp"

namespace kinerr {

nlohmann::json provenance_to_json(const Provenance& p);
/// @throws InvalidInput (field "provenance") for a binary value or a discarded value.
Provenance provenance_from_json(const nlohmann::json& j);

void to_json(nlohmann::json& j, const Provenance& p);
void from_json(const nlohmann::json& j, Provenance& p);

}  // namespace kinerr
