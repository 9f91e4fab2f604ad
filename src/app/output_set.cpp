#include "kinerr/app/output_set.hpp"

#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <nlohmann/json.hpp>

#include "kinerr/app/io.hpp"
#include "kinerr/app/sha256.hpp"
#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {

namespace fs = std::filesystem;

constexpr const char* kManifestSuffix = "-manifest.json";
constexpr int kManifestVersion = 1;

void check_name(const std::string& name, const char* field) {
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
    throw InvalidInput(field, "'" + name + "' is not a file name inside the directory");
}

/// Size and SHA-256 of a file, read in pieces.
OutputFile hash_file(const fs::path& directory, const std::string& name) {
  std::ifstream in(directory / name, std::ios::binary);
  if (!in) throw OutputError((directory / name).string() + ": cannot read the output to list it");
  OutputFile file{name, 0, {}};
  Sha256 hash;
  std::string buffer(std::size_t{1} << 20, '\0');
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    hash.update(std::string_view(buffer.data(), got));
    file.size += got;
  }
  if (in.bad()) throw OutputError((directory / name).string() + ": read failed");
  file.sha256 = hash.hex_digest();
  return file;
}

/// The files a manifest lists, if it parses as one of set `name`; empty otherwise.
std::vector<OutputFile> manifest_files(const fs::path& path, const std::string& name,
                                       std::string& problem) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    problem = "no manifest " + path.filename().string() + " (the set is unfinished)";
    return {};
  }
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("kinerr_output_set", 0) != kManifestVersion ||
      j.value("name", std::string()) != name || !j.contains("files") || !j["files"].is_array()) {
    problem = path.filename().string() + " is not a kinerr output-set manifest of '" + name + "'";
    return {};
  }
  std::vector<OutputFile> files;
  for (const auto& f : j["files"]) {
    if (!f.is_object() || !f.contains("name") || !f["name"].is_string() || !f.contains("size") ||
        !f["size"].is_number_unsigned() || !f.contains("sha256") || !f["sha256"].is_string()) {
      problem = path.filename().string() + " has a malformed file entry";
      return {};
    }
    files.push_back({f["name"].get<std::string>(), f["size"].get<std::uintmax_t>(),
                     f["sha256"].get<std::string>()});
  }
  return files;
}

bool process_is_gone(long pid) {
  return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

}  // namespace

std::string manifest_name(const std::string& set_name) { return set_name + kManifestSuffix; }

OutputSet::OutputSet(fs::path directory, std::string name)
    : directory_(std::move(directory)), name_(std::move(name)) {
  check_name(name_, "output_set.name");
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec) throw OutputError(directory_.string() + ": cannot create the directory: " + ec.message());
  // The previous set of this name: its files first, the manifest last, so that a set killed
  // halfway through this is still recognised as unfinished (no manifest) or still whole.
  std::string problem;
  const fs::path manifest = directory_ / manifest_name(name_);
  for (const OutputFile& old : manifest_files(manifest, name_, problem)) {
    if (old.name.find('/') != std::string::npos) continue;  // never outside the directory
    fs::remove(directory_ / old.name, ec);
    if (ec)
      throw OutputError((directory_ / old.name).string() + ": cannot remove: " + ec.message());
  }
  fs::remove(manifest, ec);
  if (ec) throw OutputError(manifest.string() + ": cannot remove: " + ec.message());
  remove_dead_temporaries(directory_);
}

void OutputSet::add(const std::string& file) {
  check_name(file, "output_set.file");
  if (std::find(files_.begin(), files_.end(), file) == files_.end()) files_.push_back(file);
}

std::string OutputSet::publish() const {
  nlohmann::json j{{"kinerr_output_set", kManifestVersion}, {"name", name_}};
  j["files"] = nlohmann::json::array();
  for (const std::string& file : files_) {
    const OutputFile f = hash_file(directory_, file);
    j["files"].push_back({{"name", f.name}, {"size", f.size}, {"sha256", f.sha256}});
  }
  const std::string manifest = manifest_name(name_);
  write_file_atomically(directory_ / manifest, j.dump(2) + "\n");
  return manifest;
}

OutputSetCheck check_output_set(const fs::path& directory, const std::string& name) {
  OutputSetCheck check;
  check.files = manifest_files(directory / manifest_name(name), name, check.problem);
  if (!check.problem.empty()) {
    check.files.clear();
    return check;
  }
  for (const OutputFile& f : check.files) {
    std::error_code ec;
    if (f.name.find('/') != std::string::npos || !fs::is_regular_file(directory / f.name, ec)) {
      check.problem = f.name + " is missing";
      return check;
    }
    if (fs::file_size(directory / f.name, ec) != f.size || ec) {
      check.problem = f.name + " has another size than the manifest says";
      return check;
    }
    if (hash_file(directory, f.name).sha256 != f.sha256) {
      check.problem = f.name + " has another SHA-256 than the manifest says";
      return check;
    }
  }
  check.complete = true;
  return check;
}

std::vector<std::string> find_output_sets(const fs::path& directory) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(directory, ec)) {
    const std::string file = entry.path().filename().string();
    const std::string suffix = kManifestSuffix;
    if (file.size() > suffix.size() && file[0] != '.' &&
        file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0)
      names.push_back(file.substr(0, file.size() - suffix.size()));
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::size_t remove_dead_temporaries(const fs::path& directory) {
  std::size_t removed = 0;
  std::error_code ec;
  std::vector<fs::path> dead;
  for (const auto& entry : fs::directory_iterator(directory, ec)) {
    // ".FILE.tmp.PID.N", as write_file_atomically names them.
    const std::string file = entry.path().filename().string();
    if (file.empty() || file[0] != '.') continue;
    const auto tmp = file.rfind(".tmp.");
    if (tmp == std::string::npos) continue;
    const std::string rest = file.substr(tmp + 5);
    const auto dot = rest.find('.');
    if (dot == std::string::npos || dot == 0) continue;
    const std::string pid = rest.substr(0, dot), counter = rest.substr(dot + 1);
    const auto digits = [](const std::string& s) {
      return !s.empty() &&
             std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (!digits(pid) || !digits(counter) || pid.size() > 9) continue;
    if (process_is_gone(std::stol(pid))) dead.push_back(entry.path());
  }
  for (const auto& path : dead)
    if (fs::remove(path, ec)) ++removed;
  return removed;
}

}  // namespace kinerr
