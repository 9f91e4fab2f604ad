#pragma once
// The one way the application writes a Cairo surface as PNG: encoded in memory, then written by
// io's atomic writer (private to app/: plot.cpp and sweep.cpp).
#include <filesystem>

#include <cairo.h>

namespace kinerr {

/// @throws OutputError if the path has no file name, encoding fails or the write fails.
void write_png_atomically(cairo_surface_t* surface, const std::filesystem::path& path);

}  // namespace kinerr
