#pragma once
// A run's outputs appear whole or not at all. Every file of a set is written atomically into the
// directory (app/io.hpp) and recorded; publish() then writes NAME-manifest.json, last, naming
// each file with its size and SHA-256. A directory without a valid manifest for NAME holds no
// finished set NAME: check_output_set() is the reader that says so (the CLI's `kinerr verify`
// and Python's kinerr.check_output_set use it). Opening a set removes the previous set of that
// name (the files its manifest lists, then the manifest), so that a rerun cannot mix old and new
// files, and removes the temporaries of writers that died (".FILE.tmp.PID.N" of a PID that no
// longer exists).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace kinerr {

struct OutputFile {
  std::string name;  ///< relative to the set's directory
  std::uintmax_t size = 0;
  std::string sha256;  ///< 64 lowercase hexadecimal digits
};

/// NAME-manifest.json.
std::string manifest_name(const std::string& set_name);

class OutputSet {
 public:
  /// Creates `directory`, removes the previous set `name` and dead writers' temporaries.
  /// @throws OutputError if the directory cannot be created or an old file cannot be removed;
  /// InvalidInput for an empty name or one with a '/'.
  OutputSet(std::filesystem::path directory, std::string name);

  const std::filesystem::path& directory() const { return directory_; }
  const std::string& name() const { return name_; }
  /// Records a file already written into the directory (a name relative to it).
  void add(const std::string& file);
  const std::vector<std::string>& files() const { return files_; }
  /// Hashes every recorded file and writes the manifest atomically; returns its file name.
  /// @throws OutputError if a recorded file is missing or unreadable, or the write fails.
  std::string publish() const;

 private:
  std::filesystem::path directory_;
  std::string name_;
  std::vector<std::string> files_;
};

/// What check_output_set found: complete, or the first reason why not.
struct OutputSetCheck {
  bool complete = false;
  std::string problem;  ///< empty when complete
  std::vector<OutputFile> files;
};

/// Reads NAME-manifest.json in `directory` and checks every file it names (present, same size,
/// same SHA-256). Never throws for a missing, torn or foreign manifest: that is an unfinished set.
OutputSetCheck check_output_set(const std::filesystem::path& directory, const std::string& name);

/// Names of the sets whose manifests lie in `directory` (complete or not), sorted.
std::vector<std::string> find_output_sets(const std::filesystem::path& directory);

/// Removes ".FILE.tmp.PID.N" temporaries in `directory` whose writer PID no longer runs;
/// returns how many. Temporaries of live writers are left alone.
std::size_t remove_dead_temporaries(const std::filesystem::path& directory);

}  // namespace kinerr
