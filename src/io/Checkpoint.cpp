#include "io/Checkpoint.hpp"

#include "io/Output.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <stdexcept>

namespace aeromol::io {
namespace {

constexpr char kMagic[16] = "aeromol-ckpt";
constexpr std::uint8_t kIntegers = 1, kReals = 2, kText = 3;
std::size_t widthOf(std::uint8_t kind) { return kind == kText ? 1 : 8; }
constexpr std::size_t kHeaderBytes = 16 + 4 + 4 + 8 + 8;

template <class T> void append(std::string& s, const T& v) { s.append(reinterpret_cast<const char*>(&v), sizeof(T)); }
template <class T> T take(const std::string& s, std::size_t at) {
  T v;
  std::memcpy(&v, s.data() + at, sizeof(T));
  return v;
}

}  // namespace

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void CheckpointWriter::section(const std::string& name, std::uint8_t kind, const void* data, std::uint64_t count,
                               std::size_t width) {
  append<std::uint32_t>(payload_, static_cast<std::uint32_t>(name.size()));
  payload_ += name;
  append<std::uint8_t>(payload_, kind);
  append<std::uint64_t>(payload_, count);
  payload_.append(static_cast<const char*>(data), count * width);
}

void CheckpointWriter::integers(const std::string& name, const std::vector<std::int64_t>& v) {
  section(name, kIntegers, v.data(), v.size(), 8);
}
void CheckpointWriter::text(const std::string& name, const std::string& v) { section(name, kText, v.data(), v.size(), 1); }
void CheckpointWriter::reals(const std::string& name, const std::vector<double>& v) { reals(name, v.data(), v.size()); }
void CheckpointWriter::reals(const std::string& name, const double* v, std::size_t n) {
  section(name, kReals, v, n, 8);
}

void CheckpointWriter::write(const std::string& path) const {
  std::string header(kMagic, sizeof(kMagic));
  append<std::uint32_t>(header, CheckpointReader::kVersion);
  append<std::uint32_t>(header, 0);
  append<std::uint64_t>(header, payload_.size());
  append<std::uint64_t>(header, fnv1a64(payload_));
  writeFileAtomically(path, std::vector<std::string_view>{header, payload_}, true);
}

CheckpointReader::CheckpointReader(const std::string& path) : path_(path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open checkpoint");
  std::string header(kHeaderBytes, '\0');
  f.read(header.data(), static_cast<std::streamsize>(header.size()));
  if (f.gcount() >= 16 && std::string(header.data()) == "aeromol-ckpt-1")
    throw std::runtime_error(fmt::format("{}: checkpoint format version 1 (an older aeromol); this aeromol reads "
                                         "version {}: rerun the case from its start", path, kVersion));
  // All 16 bytes of the magic, its zero padding included: the padding is outside the checksum, so
  // a damaged pad byte would otherwise pass unnoticed (found by the long fuzz run).
  if (f.gcount() < 16 || std::memcmp(header.data(), kMagic, sizeof(kMagic)) != 0)
    throw std::runtime_error(path + ": not an aeromol checkpoint");
  if (!f) throw std::runtime_error(path + ": checkpoint is truncated (header)");
  const auto version = take<std::uint32_t>(header, 16);
  if (version != kVersion)
    throw std::runtime_error(
        fmt::format("{}: checkpoint format version {}, this aeromol reads version {}", path, version, kVersion));
  if (take<std::uint32_t>(header, 20) != 0) throw std::runtime_error(path + ": checkpoint header is corrupt");
  const auto bytes = take<std::uint64_t>(header, 24), checksum = take<std::uint64_t>(header, 32);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || static_cast<std::uint64_t>(st.st_size) != kHeaderBytes + bytes)
    throw std::runtime_error(
        fmt::format("{}: checkpoint is truncated or has trailing bytes (header says {} payload "
                    "bytes, the file has {})",
                    path, bytes, static_cast<long long>(st.st_size) - static_cast<long long>(kHeaderBytes)));
  data_.resize(bytes);
  f.read(data_.data(), static_cast<std::streamsize>(bytes));
  if (!f) throw std::runtime_error(path + ": checkpoint is truncated");
  if (fnv1a64(data_) != checksum) throw std::runtime_error(path + ": checkpoint checksum mismatch (corrupt file)");
  std::size_t at = 0;
  auto need = [&](std::uint64_t n, const char* what) {
    if (n > data_.size() - at)
      throw std::runtime_error(fmt::format("{}: checkpoint section table is corrupt ({})", path, what));
  };
  while (at < data_.size()) {
    need(4, "name length");
    const auto len = take<std::uint32_t>(data_, at);
    at += 4;
    need(len, "name");
    std::string name = data_.substr(at, len);
    at += len;
    need(9, "kind and count");
    Section s;
    s.kind = take<std::uint8_t>(data_, at);
    s.count = take<std::uint64_t>(data_, at + 1);
    at += 9;
    if (s.kind != kIntegers && s.kind != kReals && s.kind != kText)
      throw std::runtime_error(fmt::format("{}: checkpoint section '{}' has an unknown kind", path, name));
    if (s.count > (data_.size() - at) / widthOf(s.kind))
      throw std::runtime_error(
          fmt::format("{}: checkpoint section '{}' claims {} values, more than the file holds", path, name, s.count));
    s.offset = at;
    at += s.count * widthOf(s.kind);
    if (!sections_.emplace(name, s).second)
      throw std::runtime_error(fmt::format("{}: checkpoint section '{}' appears twice", path, name));
  }
}

const CheckpointReader::Section& CheckpointReader::find(const std::string& name, std::uint8_t kind,
                                                        std::size_t expected) const {
  const auto it = sections_.find(name);
  if (it == sections_.end()) throw std::runtime_error(fmt::format("{}: checkpoint has no section '{}'", path_, name));
  if (it->second.kind != kind)
    throw std::runtime_error(fmt::format("{}: checkpoint section '{}' has the wrong type", path_, name));
  if (expected != SIZE_MAX && it->second.count != expected)
    throw std::runtime_error(
        fmt::format("{}: checkpoint {} has {} values, this case needs {}", path_, name, it->second.count, expected));
  return it->second;
}

std::vector<std::int64_t> CheckpointReader::integers(const std::string& name, std::size_t expected) const {
  const auto& s = find(name, kIntegers, expected);
  std::vector<std::int64_t> v(s.count);
  if (s.count) std::memcpy(v.data(), data_.data() + s.offset, s.count * 8);
  return v;
}

std::size_t CheckpointReader::count(const std::string& name) const {
  const auto it = sections_.find(name);
  if (it == sections_.end()) throw std::runtime_error(fmt::format("{}: checkpoint has no section '{}'", path_, name));
  return it->second.count;
}

std::string CheckpointReader::text(const std::string& name) const {
  const auto& s = find(name, kText, SIZE_MAX);
  return data_.substr(s.offset, s.count);
}

void CheckpointReader::reals(const std::string& name, double* out, std::size_t expected) const {
  const auto& s = find(name, kReals, expected);
  if (s.count) std::memcpy(out, data_.data() + s.offset, s.count * 8);
}

std::vector<double> CheckpointReader::reals(const std::string& name, std::size_t expected) const {
  const auto& s = find(name, kReals, expected);
  std::vector<double> v(s.count);
  if (s.count) std::memcpy(v.data(), data_.data() + s.offset, s.count * 8);
  return v;
}

}  // namespace aeromol::io
