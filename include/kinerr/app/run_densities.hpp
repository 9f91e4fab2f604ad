#pragma once
// The typed keys of a run's results and the densities of one run: which method made a density
// and on which of the configuration's grids. The names (to_string) are those of the files
// (NAME-METHOD-GRID.npy), the report and the Python module; the enumerators are in the names'
// alphabetical order, so that iterating a run's densities visits them in the order the files
// and reports have always listed them.
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "kinerr/core/grid.hpp"

namespace kinerr {

/// A method that computes densities.
enum class Method {
  brute_force,
  exact,
  fourier,
  gaussian_first_order,
  gaussian_second_order,
  monte_carlo
};
/// A grid a configuration can ask for (grids.NAME).
enum class GridName { cartesian, full, orientation, polar };

const char* to_string(Method method);
const char* to_string(GridName grid);
/// The method or grid of that name; nullopt for another name.
std::optional<Method> parse_method(std::string_view name);
std::optional<GridName> parse_grid_name(std::string_view name);
/// parse_grid_name() of a name the run made itself. @throws std::logic_error for another.
GridName grid_name(std::string_view name);

/// Every density of a run: at most one per (method, grid). Iterates by method, then grid, in
/// enum order.
struct RunDensities {
  std::map<Method, std::map<GridName, GridDensity>> by_method;

  bool contains(Method method) const { return by_method.count(method) > 0; }
  bool contains(Method method, GridName grid) const { return find(method, grid) != nullptr; }
  /// The density, or nullptr if the run did not compute it.
  const GridDensity* find(Method method, GridName grid) const;
  /// @throws std::out_of_range naming the method and the grid if the run did not compute it.
  const GridDensity& at(Method method, GridName grid) const;
  /// The densities of one method by grid. @throws std::out_of_range naming the method.
  const std::map<GridName, GridDensity>& at(Method method) const;
  /// The slot for (method, grid), created empty if missing.
  GridDensity& operator()(Method method, GridName grid) { return by_method[method][grid]; }

  auto begin() const { return by_method.begin(); }
  auto end() const { return by_method.end(); }
  auto begin() { return by_method.begin(); }
  auto end() { return by_method.end(); }
  bool empty() const { return by_method.empty(); }
};

}  // namespace kinerr
