#include "kinerr/app/run_densities.hpp"

#include <array>
#include <stdexcept>
#include <utility>

namespace kinerr {

namespace {

constexpr std::array<std::pair<Method, const char*>, 6> kMethods{{
    {Method::brute_force, "brute_force"},
    {Method::exact, "exact"},
    {Method::fourier, "fourier"},
    {Method::gaussian_first_order, "gaussian_first_order"},
    {Method::gaussian_second_order, "gaussian_second_order"},
    {Method::monte_carlo, "monte_carlo"},
}};
constexpr std::array<std::pair<GridName, const char*>, 4> kGrids{{
    {GridName::cartesian, "cartesian"},
    {GridName::full, "full"},
    {GridName::orientation, "orientation"},
    {GridName::polar, "polar"},
}};

template <class Key, std::size_t N>
const char* name_of(const std::array<std::pair<Key, const char*>, N>& table, Key key) {
  for (const auto& [k, name] : table)
    if (k == key) return name;
  return "?";
}

template <class Key, std::size_t N>
std::optional<Key> key_of(const std::array<std::pair<Key, const char*>, N>& table,
                          std::string_view name) {
  for (const auto& [k, n] : table)
    if (name == n) return k;
  return std::nullopt;
}

}  // namespace

const char* to_string(Method method) { return name_of(kMethods, method); }
const char* to_string(GridName grid) { return name_of(kGrids, grid); }
std::optional<Method> parse_method(std::string_view name) { return key_of(kMethods, name); }
std::optional<GridName> parse_grid_name(std::string_view name) { return key_of(kGrids, name); }

GridName grid_name(std::string_view name) {
  if (const auto grid = parse_grid_name(name)) return *grid;
  throw std::logic_error("not a grid name: '" + std::string(name) + "'");
}

const GridDensity* RunDensities::find(Method method, GridName grid) const {
  const auto m = by_method.find(method);
  if (m == by_method.end()) return nullptr;
  const auto g = m->second.find(grid);
  return g == m->second.end() ? nullptr : &g->second;
}

const GridDensity& RunDensities::at(Method method, GridName grid) const {
  if (const GridDensity* d = find(method, grid)) return *d;
  throw std::out_of_range(std::string("the run has no ") + to_string(method) + " density on grid " +
                          to_string(grid));
}

const std::map<GridName, GridDensity>& RunDensities::at(Method method) const {
  const auto m = by_method.find(method);
  if (m == by_method.end())
    throw std::out_of_range(std::string("the run has no ") + to_string(method) + " densities");
  return m->second;
}

}  // namespace kinerr
