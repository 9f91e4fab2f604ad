#pragma once
// Files: densities as .npy (float64, C order) with a JSON sidecar naming axes, normalisation,
// method and parameters. Every file is written to a temporary name in the same directory and
// renamed into place, so no half-written output is ever left behind.
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinerr/core/grid.hpp"

namespace kinerr {

/// Writes `contents` to `path` atomically: a temporary file in the same directory is written,
/// flushed to disk (fsync) and renamed onto `path`; missing parent directories are created. On
/// failure the temporary file is removed and `path` is left as it was.
/// @throws OutputError naming the path on any failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& contents);

/// Encodes a float64 C-order array in NPY format version 1.0 (dtype '<f8', fortran_order False);
/// the header is padded with spaces so that the data starts at a multiple of 64 bytes.
/// @throws InvalidInput if the product of `shape` differs from values.size().
std::string encode_npy(std::span<const std::size_t> shape, std::span<const double> values);
/// Decodes what encode_npy writes (float64, little-endian, C order; NPY versions 1.0 to 3.0).
/// @throws InvalidInput if the bytes are not such an array.
std::vector<double> decode_npy(const std::string& bytes, std::vector<std::size_t>& shape);

/// JSON sidecar of a density: kind, axes (name, unit, start, step, count), normalisation,
/// sampling, method, parameters, shape, dtype ("float64"), order ("C") and index (e.g.
/// "values[i_x, i_y]"), plus `extra` merged in (objects merged recursively, other keys replaced).
/// @throws InvalidInput if `extra` is neither null nor an object.
nlohmann::json density_sidecar(const GridDensity& density, const nlohmann::json& extra = {});

/// Writes STEM.npy and STEM.json, each atomically.
/// @throws InvalidInput if values.size() does not match the axes; OutputError if a file cannot
/// be written.
void write_density(const std::filesystem::path& stem, const GridDensity& density,
                   const nlohmann::json& extra = {});

}  // namespace kinerr
