#include "kinerr/app/provenance_json.hpp"

#include "kinerr/core/errors.hpp"

namespace kinerr {

nlohmann::json provenance_to_json(const Provenance& p) {
  switch (p.kind()) {
    case Provenance::Kind::null:
      return nullptr;
    case Provenance::Kind::boolean:
      return p.get<bool>();
    case Provenance::Kind::integer:
      return p.get<std::int64_t>();
    case Provenance::Kind::unsigned_integer:
      return p.get<std::uint64_t>();
    case Provenance::Kind::real:
      return p.get<double>();
    case Provenance::Kind::string:
      return p.get<std::string>();
    case Provenance::Kind::array: {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& item : p.items()) a.push_back(provenance_to_json(item));
      return a;
    }
    case Provenance::Kind::record: {
      nlohmann::json o = nlohmann::json::object();
      // nlohmann::json's emplace keeps the first of equal keys, as Provenance does.
      for (const auto& [key, value] : p.fields()) o.emplace(key, provenance_to_json(value));
      return o;
    }
  }
  return nullptr;
}

Provenance provenance_from_json(const nlohmann::json& j) {
  using V = nlohmann::json::value_t;
  switch (j.type()) {
    case V::null:
      return nullptr;
    case V::boolean:
      return j.get<bool>();
    case V::number_integer:
      return j.get<std::int64_t>();
    case V::number_unsigned:
      return j.get<std::uint64_t>();
    case V::number_float:
      return j.get<double>();
    case V::string:
      return j.get<std::string>();
    case V::array: {
      Provenance a = Provenance::array();
      for (const auto& item : j) a.push_back(provenance_from_json(item));
      return a;
    }
    case V::object: {
      Provenance o = Provenance::object();
      for (const auto& [key, value] : j.items()) o[key] = provenance_from_json(value);
      return o;
    }
    default:
      throw InvalidInput("provenance", "binary and discarded JSON values have no provenance kind");
  }
}

void to_json(nlohmann::json& j, const Provenance& p) { j = provenance_to_json(p); }
void from_json(const nlohmann::json& j, Provenance& p) { p = provenance_from_json(j); }

}  // namespace kinerr
