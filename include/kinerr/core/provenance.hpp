#pragma once
// Provenance: how a density, model or plan was made, as an ordered tree of named values. Numbers
// keep their kind (signed or unsigned integer, double), as do booleans and strings; arrays and
// records nest. The numerics fill it; only the application serialises it
// (app/provenance_json.hpp), so the core needs no JSON library.
//
// The construction syntax follows nlohmann::json's, so that describe() bodies read as before:
//   Provenance p{{"family", "von_mises"}, {"kappa", 2.0}};   // a record
//   Provenance a{1, 2, 3};                                   // an array
// A braced list is a record when every element is a two-element array whose first element is a
// string, and an array otherwise (the same rule as nlohmann::json, so conversions agree).
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace kinerr {

class Provenance {
 public:
  using Array = std::vector<Provenance>;
  /// Fields in insertion order; keys are unique.
  using Record = std::vector<std::pair<std::string, Provenance>>;
  enum class Kind { null, boolean, integer, unsigned_integer, real, string, array, record };

  Provenance() = default;
  Provenance(std::nullptr_t) {}
  Provenance(bool value) : value_(value) {}
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  Provenance(T value) {
    if constexpr (std::is_signed_v<T>)
      value_ = static_cast<std::int64_t>(value);
    else
      value_ = static_cast<std::uint64_t>(value);
  }
  template <class T, std::enable_if_t<std::is_floating_point_v<T>, int> = 0>
  Provenance(T value) : value_(static_cast<double>(value)) {}
  Provenance(const char* value) : value_(std::string(value)) {}
  Provenance(std::string value) : value_(std::move(value)) {}
  Provenance(std::string_view value) : value_(std::string(value)) {}
  template <class T>
  Provenance(const std::vector<T>& values) : value_(Array(values.begin(), values.end())) {}
  Provenance(std::initializer_list<Provenance> items);

  static Provenance array(std::initializer_list<Provenance> items = {});
  static Provenance object();  ///< an empty record

  Kind kind() const { return static_cast<Kind>(value_.index()); }
  bool is_null() const { return kind() == Kind::null; }
  bool is_boolean() const { return kind() == Kind::boolean; }
  bool is_number() const;
  bool is_string() const { return kind() == Kind::string; }
  bool is_array() const { return kind() == Kind::array; }
  bool is_object() const { return kind() == Kind::record; }

  /// Number of elements (array), fields (record), 0 for null, 1 otherwise.
  std::size_t size() const;
  bool contains(std::string_view key) const;
  /// The field `key`; a null value becomes an empty record and a missing field is appended.
  /// @throws std::logic_error if this is neither null nor a record.
  Provenance& operator[](std::string_view key);
  /// @throws std::out_of_range if this is not a record with field `key`.
  const Provenance& operator[](std::string_view key) const;
  const Provenance& at(std::string_view key) const { return (*this)[key]; }
  /// Array element; @throws std::out_of_range. Both constnesses, so that p[0] on a mutable value
  /// is not ambiguous with operator[](std::string_view) (0 also converts to a const char*).
  const Provenance& operator[](std::size_t index) const;
  Provenance& operator[](std::size_t index);
  /// Appends to an array; a null value becomes an empty array. @throws std::logic_error.
  void push_back(Provenance value);
  /// Removes field `key` if present; returns how many were removed (0 or 1).
  std::size_t erase(std::string_view key);
  /// Sets every field of `other` (a record) in this record, replacing equal keys (shallow).
  void update(const Provenance& other);

  /// The value as T (bool, an arithmetic type or std::string); numbers convert between kinds.
  /// @throws std::logic_error if the kind does not fit.
  template <class T>
  T get() const;
  /// The field `key` as T if this record has it, else `fallback` (as nlohmann::json::value).
  template <class T>
  T value(std::string_view key, T fallback) const {
    return contains(key) ? (*this)[key].get<T>() : fallback;
  }
  std::string value(std::string_view key, const char* fallback) const {
    return value<std::string>(key, std::string(fallback));
  }

  const Array& items() const;    ///< @throws std::logic_error unless an array
  const Record& fields() const;  ///< @throws std::logic_error unless a record

  /// Compact JSON-like text, fields in insertion order, doubles in shortest round-trip form:
  /// a deterministic key for caches and messages (files are written by the application).
  std::string dump() const;

  bool operator==(const Provenance&) const = default;

 private:
  std::variant<std::nullptr_t, bool, std::int64_t, std::uint64_t, double, std::string, Array,
               Record>
      value_;

  double number() const;
  [[noreturn]] void wrong_kind(const char* wanted) const;
};

template <class T>
T Provenance::get() const {
  if constexpr (std::is_same_v<T, bool>) {
    if (!is_boolean()) wrong_kind("a boolean");
    return std::get<bool>(value_);
  } else if constexpr (std::is_arithmetic_v<T>) {
    if (kind() == Kind::integer) return static_cast<T>(std::get<std::int64_t>(value_));
    if (kind() == Kind::unsigned_integer) return static_cast<T>(std::get<std::uint64_t>(value_));
    return static_cast<T>(number());
  } else {
    static_assert(std::is_same_v<T, std::string>, "get<T>: bool, arithmetic or std::string");
    if (!is_string()) wrong_kind("a string");
    return std::get<std::string>(value_);
  }
}

}  // namespace kinerr
