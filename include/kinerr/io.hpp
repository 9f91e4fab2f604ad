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

#include "kinerr/grid.hpp"

namespace kinerr {

/// Writes `contents` to `path` atomically (temporary file + rename).
/// @throws OutputError naming the path on any failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& contents);

/// Encodes a float64 C-order array in NPY format version 1.0.
std::string encode_npy(std::span<const std::size_t> shape, std::span<const double> values);
/// Decodes what encode_npy writes (float64, little-endian, C order).
/// @throws InvalidInput if the bytes are not such an array.
std::vector<double> decode_npy(const std::string& bytes, std::vector<std::size_t>& shape);

/// JSON sidecar of a density: kind, axes (name, unit, start, step, count), normalisation,
/// sampling, method, parameters, plus `extra` merged in.
nlohmann::json density_sidecar(const GridDensity& density, const nlohmann::json& extra = {});

/// Writes STEM.npy and STEM.json. @throws OutputError.
void write_density(const std::filesystem::path& stem, const GridDensity& density,
                   const nlohmann::json& extra = {});

}  // namespace kinerr
