#pragma once
// Checkpoint files: a versioned header, named sections of 64-bit integers or doubles, and a
// checksum of the payload. A reader sees each section by name and states the length it expects,
// so a file from another case, a truncated file or a corrupt length is refused with one line
// naming the file and the section, before anything of its size is allocated. Writing goes to a
// temporary name, is flushed to disk, checked and renamed, so a checkpoint is whole or absent.
//
// Layout (little-endian, as the machine writes it):
//   magic "aeromol-ckpt" (16 bytes) | version u32 | reserved u32 | payload bytes u64 | FNV-1a u64
//   payload: sections, each  name length u32 | name | kind u8 | count u64 | values
//   kinds: 1 integers (i64), 2 reals (f64), 3 text (count bytes)
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace aeromol::io {

class CheckpointWriter {
public:
  void integers(const std::string& name, const std::vector<std::int64_t>& v);
  void integer(const std::string& name, std::int64_t v) { integers(name, {v}); }
  void reals(const std::string& name, const std::vector<double>& v);
  void reals(const std::string& name, const double* v, std::size_t n);
  void real(const std::string& name, double v) { reals(name, {v}); }
  void text(const std::string& name, const std::string& v);
  // Writes path atomically (temporary file, fsync, rename); throws naming the file on any failure.
  void write(const std::string& path) const;

private:
  void section(const std::string& name, std::uint8_t kind, const void* data, std::uint64_t count, std::size_t width);
  std::string payload_;
};

class CheckpointReader {
public:
  static constexpr std::uint32_t kVersion = 2;
  // Reads and verifies the whole file (header, checksum, section table); throws naming the file.
  explicit CheckpointReader(const std::string& path);

  bool has(const std::string& name) const { return sections_.count(name) != 0; }
  // The section's values; `expected` (if not SIZE_MAX) is the count this case needs.
  std::vector<std::int64_t> integers(const std::string& name, std::size_t expected = SIZE_MAX) const;
  std::int64_t integer(const std::string& name) const { return integers(name, 1)[0]; }
  std::vector<double> reals(const std::string& name, std::size_t expected = SIZE_MAX) const;
  // Into `out` (room for exactly `expected` values, which the section must hold): no copy of a
  // large section (a reduced basis) on the way.
  void reals(const std::string& name, double* out, std::size_t expected) const;
  // How many values the section holds (its kind unchecked); throws if absent.
  std::size_t count(const std::string& name) const;
  double real(const std::string& name) const { return reals(name, 1)[0]; }
  std::string text(const std::string& name) const;
  const std::string& path() const { return path_; }

private:
  struct Section {
    std::uint8_t kind;
    std::uint64_t count;
    std::size_t offset;  // of the values in data_
  };
  const Section& find(const std::string& name, std::uint8_t kind, std::size_t expected) const;
  std::string path_, data_;
  std::map<std::string, Section> sections_;
};

// FNV-1a (64 bit) of a byte string: the payload checksum.
std::uint64_t fnv1a64(const std::string& bytes);

}  // namespace aeromol::io
