#include "kinerr/app/io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <system_error>

#include "kinerr/app/provenance_json.hpp"
#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& path, const std::string& what, int error_number) {
  throw OutputError(path.string() + ": " + what + ": " + std::strerror(error_number));
}

/// Closes a descriptor and removes the temporary file unless the write was committed.
class TemporaryFile {
 public:
  TemporaryFile(fs::path path, int fd) : path_(std::move(path)), fd_(fd) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(path_.c_str());
  }
  int fd() const { return fd_; }
  /// Closes the descriptor; returns 0 or the errno of a failed close.
  int close() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc == 0 ? 0 : errno;
  }
  void commit() { committed_ = true; }

 private:
  fs::path path_;
  int fd_;
  bool committed_ = false;
};

std::atomic<unsigned> temporary_counter{0};

constexpr std::string_view kNpyMagic{"\x93NUMPY", 6};
/// The NPY format requires magic + version + length + header to be a multiple of 64 bytes so
/// that the data is aligned.
constexpr std::size_t kNpyAlignment = 64;
constexpr std::size_t kNpyPreambleV1 = 10;  // magic (6) + version (2) + uint16 header length

std::string shape_tuple(std::span<const std::size_t> shape) {
  std::string tuple = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) tuple += ", ";
    tuple += std::to_string(shape[i]);
  }
  if (shape.size() == 1) tuple += ",";  // Python's one-element tuple
  return tuple + ")";
}

[[noreturn]] void bad_npy(const std::string& rule) { throw InvalidInput("npy", rule); }

/// Minimal reader for the header dictionary NPY writers produce: a Python dict literal with
/// string keys whose values are strings, True/False, or tuples of integers.
class HeaderParser {
 public:
  explicit HeaderParser(std::string_view text) : text_(text) {}

  void parse(std::string& descr, bool& fortran_order, std::vector<std::size_t>& shape) {
    bool have_descr = false, have_order = false, have_shape = false;
    expect('{');
    while (true) {
      skip_space();
      if (peek() == '}') break;
      const std::string key = quoted();
      expect(':');
      if (key == "descr") {
        descr = quoted();
        have_descr = true;
      } else if (key == "fortran_order") {
        fortran_order = boolean();
        have_order = true;
      } else if (key == "shape") {
        shape = tuple();
        have_shape = true;
      } else {
        bad_npy("unexpected header key '" + key + "'");
      }
      skip_space();
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      skip_space();
      if (peek() != '}') bad_npy("malformed header dictionary");
    }
    if (!have_descr || !have_order || !have_shape)
      bad_npy("header needs 'descr', 'fortran_order' and 'shape'");
  }

 private:
  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }
  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void expect(char c) {
    skip_space();
    if (peek() != c) bad_npy(std::string("malformed header: expected '") + c + "'");
    ++pos_;
  }
  std::string quoted() {
    skip_space();
    const char quote = peek();
    if (quote != '\'' && quote != '"') bad_npy("malformed header: expected a string");
    const std::size_t end = text_.find(quote, pos_ + 1);
    if (end == std::string_view::npos) bad_npy("malformed header: unterminated string");
    std::string value(text_.substr(pos_ + 1, end - pos_ - 1));
    pos_ = end + 1;
    return value;
  }
  bool boolean() {
    skip_space();
    if (text_.substr(pos_, 4) == "True") {
      pos_ += 4;
      return true;
    }
    if (text_.substr(pos_, 5) == "False") {
      pos_ += 5;
      return false;
    }
    bad_npy("malformed header: expected True or False");
  }
  std::vector<std::size_t> tuple() {
    std::vector<std::size_t> values;
    expect('(');
    while (true) {
      skip_space();
      if (peek() == ')') break;
      if (!(peek() >= '0' && peek() <= '9')) bad_npy("malformed header: bad shape entry");
      std::size_t value = 0;
      while (peek() >= '0' && peek() <= '9') {
        const auto digit = static_cast<std::size_t>(peek() - '0');
        if (value > (SIZE_MAX - digit) / 10) bad_npy("shape entry too large");
        value = value * 10 + digit;
        ++pos_;
      }
      values.push_back(value);
      skip_space();
      if (peek() == ',')
        ++pos_;
      else if (peek() != ')')
        bad_npy("malformed header: bad shape tuple");
    }
    ++pos_;
    return values;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

std::string index_expression(const GridDensity& density) {
  std::string index = "values[";
  for (std::size_t i = 0; i < density.axes.size(); ++i) {
    if (i > 0) index += ", ";
    index += "i_" + density.axes[i].name;
  }
  return index + "]";
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, const std::string& contents) {
  if (path.empty() || !path.has_filename())
    throw OutputError("'" + path.string() + "': not a file name");
  const fs::path parent = path.parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) fail(path, "cannot create directory " + parent.string(), ec.value());
  }

  // Same directory as the target, so that rename() is atomic (same file system).
  int fd = -1;
  fs::path temporary;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    // Hidden name ".NAME.tmp.PID.N" (built by appending: g++ 12 warns falsely on "." + s).
    std::string name(1, '.');
    name += path.filename().string();
    name += ".tmp.";
    name += std::to_string(::getpid());
    name += '.';
    name += std::to_string(temporary_counter.fetch_add(1));
    temporary = path;
    temporary.replace_filename(name);
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) fail(path, "cannot create temporary file", errno);
  }
  if (fd < 0) fail(path, "cannot create temporary file", EEXIST);
  TemporaryFile file(temporary, fd);

  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t written = ::write(file.fd(), data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      fail(path, "write failed", errno);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  if (::fsync(file.fd()) != 0) fail(path, "flush failed", errno);
  if (const int error = file.close(); error != 0) fail(path, "close failed", error);
  if (::rename(temporary.c_str(), path.c_str()) != 0) fail(path, "rename failed", errno);
  file.commit();
  // Make the rename itself durable; the file is complete either way, so errors are ignored.
  const fs::path directory = parent.empty() ? fs::path(".") : parent;
  if (const int dir_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

std::string encode_npy(std::span<const std::size_t> shape, std::span<const double> values) {
  std::size_t count = 1;
  for (std::size_t extent : shape) {
    if (extent != 0 && count > SIZE_MAX / extent) throw InvalidInput("npy.shape", "too large");
    count *= extent;
  }
  if (count != values.size())
    throw InvalidInput("npy.shape", "product " + std::to_string(count) + " differs from the " +
                                        std::to_string(values.size()) + " values given");

  std::string header =
      "{'descr': '<f8', 'fortran_order': False, 'shape': " + shape_tuple(shape) + ", }";
  // Pad with spaces and end with a newline so that the data starts on a 64-byte boundary.
  const std::size_t unpadded = kNpyPreambleV1 + header.size() + 1;
  header.append((kNpyAlignment - unpadded % kNpyAlignment) % kNpyAlignment, ' ');
  header += '\n';
  if (header.size() > UINT16_MAX) throw InvalidInput("npy.shape", "header too long for NPY 1.0");

  std::string bytes;
  bytes.reserve(kNpyPreambleV1 + header.size() + 8 * values.size());
  bytes += kNpyMagic;
  bytes += '\x01';
  bytes += '\x00';
  bytes += static_cast<char>(header.size() & 0xFF);
  bytes += static_cast<char>(header.size() >> 8);
  bytes += header;
  // Explicit little-endian bytes, whatever the host's byte order.
  for (double v : values) {
    const auto word = std::bit_cast<std::uint64_t>(v);
    for (int b = 0; b < 8; ++b) bytes += static_cast<char>((word >> (8 * b)) & 0xFF);
  }
  return bytes;
}

std::vector<double> decode_npy(const std::string& bytes, std::vector<std::size_t>& shape) {
  if (bytes.size() < kNpyPreambleV1 || std::string_view(bytes).substr(0, 6) != kNpyMagic)
    bad_npy("not an NPY file (bad magic)");
  const auto byte = [&](std::size_t i) {
    return static_cast<std::size_t>(static_cast<unsigned char>(bytes[i]));
  };
  const std::size_t major = byte(6);
  std::size_t header_length = 0, preamble = 0;
  if (major == 1) {
    header_length = byte(8) | (byte(9) << 8);
    preamble = kNpyPreambleV1;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) bad_npy("truncated preamble");
    header_length = byte(8) | (byte(9) << 8) | (byte(10) << 16) | (byte(11) << 24);
    preamble = 12;
  } else {
    bad_npy("unsupported NPY version " + std::to_string(major));
  }
  if (bytes.size() - preamble < header_length) bad_npy("truncated header");

  std::string descr;
  bool fortran_order = false;
  std::vector<std::size_t> parsed_shape;
  HeaderParser(std::string_view(bytes).substr(preamble, header_length))
      .parse(descr, fortran_order, parsed_shape);
  if (descr != "<f8") bad_npy("dtype '" + descr + "' is not little-endian float64 ('<f8')");
  if (fortran_order) bad_npy("Fortran-order arrays are not supported");

  std::size_t count = 1;
  for (std::size_t extent : parsed_shape) {
    if (extent != 0 && count > SIZE_MAX / 8 / extent) bad_npy("shape too large");
    count *= extent;
  }
  const std::size_t offset = preamble + header_length;
  if (bytes.size() - offset != 8 * count)
    bad_npy("data holds " + std::to_string(bytes.size() - offset) + " bytes, shape needs " +
            std::to_string(8 * count));

  std::vector<double> values(count);
  for (std::size_t i = 0; i < count; ++i) {
    std::uint64_t word = 0;
    for (std::size_t b = 0; b < 8; ++b)
      word |= static_cast<std::uint64_t>(byte(offset + 8 * i + b)) << (8 * b);
    values[i] = std::bit_cast<double>(word);
  }
  shape = std::move(parsed_shape);
  return values;
}

nlohmann::json density_sidecar(const GridDensity& density, const nlohmann::json& extra) {
  if (!extra.is_null() && !extra.is_object())
    throw InvalidInput("sidecar.extra", "must be a JSON object");
  nlohmann::json j;
  j["kind"] = to_string(density.kind);
  j["axes"] = nlohmann::json::array();
  std::vector<std::size_t> shape;
  for (const Axis& axis : density.axes) {
    j["axes"].push_back(provenance_to_json(axis.describe()));
    shape.push_back(axis.count);
  }
  j["normalisation"] = density.normalisation();
  j["sampling"] = density.sampling;
  j["method"] = density.method;
  j["parameters"] = density.parameters.is_null() ? nlohmann::json::object()
                                                 : provenance_to_json(density.parameters);
  j["shape"] = shape;
  j["dtype"] = "float64";
  j["order"] = "C";
  j["index"] = index_expression(density);
  if (extra.is_object()) j.update(extra, /*merge_objects=*/true);
  return j;
}

void write_density(const std::filesystem::path& stem, const GridDensity& density,
                   const nlohmann::json& extra) {
  if (density.axes.empty() || density.values.size() != density.size())
    throw InvalidInput("density.values", "holds " + std::to_string(density.values.size()) +
                                             " values, its axes need " +
                                             std::to_string(density.size()));
  std::vector<std::size_t> shape;
  for (const Axis& axis : density.axes) shape.push_back(axis.count);
  const nlohmann::json sidecar = density_sidecar(density, extra);
  fs::path npy = stem, json = stem;
  npy += ".npy";
  json += ".json";
  write_file_atomically(npy, encode_npy(shape, density.values));
  write_file_atomically(json, sidecar.dump(2) + "\n");
}

}  // namespace kinerr
