#include "kinerr/core/provenance.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace kinerr {

namespace {

bool is_field(const Provenance& p) {
  return p.is_array() && p.size() == 2 && p.items().front().is_string();
}

void append_quoted(std::string& out, const std::string& text) {
  out += '"';
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  out += '"';
}

template <class T>
void append_number(std::string& out, T value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  out.append(buffer, end);
}

void dump_into(std::string& out, const Provenance& p) {
  switch (p.kind()) {
    case Provenance::Kind::null:
      out += "null";
      return;
    case Provenance::Kind::boolean:
      out += p.get<bool>() ? "true" : "false";
      return;
    case Provenance::Kind::integer:
      append_number(out, p.get<std::int64_t>());
      return;
    case Provenance::Kind::unsigned_integer:
      append_number(out, p.get<std::uint64_t>());
      return;
    case Provenance::Kind::real: {
      const double v = p.get<double>();
      if (std::isfinite(v))
        append_number(out, v);
      else
        out += std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
      return;
    }
    case Provenance::Kind::string:
      append_quoted(out, p.get<std::string>());
      return;
    case Provenance::Kind::array: {
      out += '[';
      bool first = true;
      for (const auto& item : p.items()) {
        if (!first) out += ',';
        first = false;
        dump_into(out, item);
      }
      out += ']';
      return;
    }
    case Provenance::Kind::record: {
      out += '{';
      bool first = true;
      for (const auto& [key, value] : p.fields()) {
        if (!first) out += ',';
        first = false;
        append_quoted(out, key);
        out += ':';
        dump_into(out, value);
      }
      out += '}';
      return;
    }
  }
}

}  // namespace

Provenance::Provenance(std::initializer_list<Provenance> items) {
  if (items.size() > 0 && std::all_of(items.begin(), items.end(), is_field)) {
    Record record;
    for (const auto& item : items) {
      const Array& pair = item.items();
      const std::string& key = std::get<std::string>(pair[0].value_);
      // The first of equal keys wins, as in nlohmann::json's emplace.
      const bool seen = std::any_of(record.begin(), record.end(),
                                    [&](const auto& field) { return field.first == key; });
      if (!seen) record.emplace_back(key, pair[1]);
    }
    value_ = std::move(record);
  } else {
    value_ = Array(items.begin(), items.end());
  }
}

Provenance Provenance::array(std::initializer_list<Provenance> items) {
  Provenance p;
  p.value_ = Array(items.begin(), items.end());
  return p;
}

Provenance Provenance::object() {
  Provenance p;
  p.value_ = Record();
  return p;
}

bool Provenance::is_number() const {
  return kind() == Kind::integer || kind() == Kind::unsigned_integer || kind() == Kind::real;
}

std::size_t Provenance::size() const {
  if (is_null()) return 0;
  if (is_array()) return std::get<Array>(value_).size();
  if (is_object()) return std::get<Record>(value_).size();
  return 1;
}

bool Provenance::contains(std::string_view key) const {
  if (!is_object()) return false;
  const Record& r = std::get<Record>(value_);
  return std::any_of(r.begin(), r.end(), [&](const auto& f) { return f.first == key; });
}

Provenance& Provenance::operator[](std::string_view key) {
  if (is_null()) value_ = Record();
  if (!is_object()) wrong_kind("a record");
  Record& r = std::get<Record>(value_);
  for (auto& field : r)
    if (field.first == key) return field.second;
  return r.emplace_back(std::string(key), Provenance()).second;
}

const Provenance& Provenance::operator[](std::string_view key) const {
  if (is_object())
    for (const auto& field : std::get<Record>(value_))
      if (field.first == key) return field.second;
  throw std::out_of_range("provenance: no field \"" + std::string(key) + "\"");
}

const Provenance& Provenance::operator[](std::size_t index) const {
  if (!is_array() || index >= std::get<Array>(value_).size())
    throw std::out_of_range("provenance: no element " + std::to_string(index));
  return std::get<Array>(value_)[index];
}

Provenance& Provenance::operator[](std::size_t index) {
  return const_cast<Provenance&>(std::as_const(*this)[index]);
}

void Provenance::push_back(Provenance value) {
  if (is_null()) value_ = Array();
  if (!is_array()) wrong_kind("an array");
  std::get<Array>(value_).push_back(std::move(value));
}

std::size_t Provenance::erase(std::string_view key) {
  if (!is_object()) return 0;
  Record& r = std::get<Record>(value_);
  const auto it = std::find_if(r.begin(), r.end(), [&](const auto& f) { return f.first == key; });
  if (it == r.end()) return 0;
  r.erase(it);
  return 1;
}

void Provenance::update(const Provenance& other) {
  if (is_null()) value_ = Record();
  if (!is_object() || !other.is_object()) wrong_kind("a record");
  for (const auto& [key, value] : other.fields()) (*this)[key] = value;
}

const Provenance::Array& Provenance::items() const {
  if (!is_array()) wrong_kind("an array");
  return std::get<Array>(value_);
}

const Provenance::Record& Provenance::fields() const {
  if (!is_object()) wrong_kind("a record");
  return std::get<Record>(value_);
}

std::string Provenance::dump() const {
  std::string out;
  dump_into(out, *this);
  return out;
}

double Provenance::number() const {
  if (kind() != Kind::real) wrong_kind("a number");
  return std::get<double>(value_);
}

void Provenance::wrong_kind(const char* wanted) const {
  static constexpr const char* kNames[] = {
      "null",     "a boolean", "an integer", "an unsigned integer",
      "a double", "a string",  "an array",   "a record"};
  throw std::logic_error(std::string("provenance: ") + kNames[value_.index()] + " is not " +
                         wanted);
}

}  // namespace kinerr
