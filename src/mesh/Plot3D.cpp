#include "mesh/Plot3D.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace aeromol::mesh {
namespace {

using Dims = std::array<int, 3>;  // nk == 1 for 2-D files

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

constexpr std::size_t kSaturated = std::numeric_limits<std::size_t>::max();
std::size_t satMul(std::size_t a, std::size_t b) { return (a != 0 && b > kSaturated / a) ? kSaturated : a * b; }
std::size_t satAdd(std::size_t a, std::size_t b) { return b > kSaturated - a ? kSaturated : a + b; }

std::size_t pointCount(const Dims& d) {
  return satMul(satMul(static_cast<std::size_t>(d[0]), static_cast<std::size_t>(d[1])), static_cast<std::size_t>(d[2]));
}
std::string dimsText(const Dims& d, int dimc) {
  return dimc == 2 ? fmt::format("{}x{}", d[0], d[1]) : fmt::format("{}x{}x{}", d[0], d[1], d[2]);
}
const char* coordNames(int dimc) { return dimc == 2 ? "(x, y)" : "(x, y, z)"; }

// ---------------------------------------------------------------------------------------------
// File access

std::string readWholeFile(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) fail(path, "cannot open Plot3D grid file: no such file");
  if (std::filesystem::is_directory(st)) fail(path, "cannot read Plot3D grid file: it is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, fmt::format("cannot open Plot3D grid file for reading ({})", std::strerror(errno)));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) fail(path, "cannot determine the size of the Plot3D grid file");
  in.seekg(0, std::ios::beg);
  std::string data(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !in.read(data.data(), size))
    fail(path, fmt::format("read error after {} of {} bytes of the Plot3D grid file", in.gcount(), size));
  return data;
}

// Little/big-endian decoding of a byte buffer, independent of the host byte order.
struct Bytes {
  const unsigned char* p = nullptr;
  std::size_t n = 0;
  bool big = false;

  std::uint32_t u32(std::size_t off) const {
    const unsigned char* q = p + off;
    return big ? (std::uint32_t(q[0]) << 24) | (std::uint32_t(q[1]) << 16) | (std::uint32_t(q[2]) << 8) | q[3]
               : (std::uint32_t(q[3]) << 24) | (std::uint32_t(q[2]) << 16) | (std::uint32_t(q[1]) << 8) | q[0];
  }
  std::int32_t i32(std::size_t off) const {
    const std::uint32_t u = u32(off);
    std::int32_t v;
    std::memcpy(&v, &u, 4);
    return v;
  }
  double f32(std::size_t off) const {
    const std::uint32_t u = u32(off);
    float v;
    std::memcpy(&v, &u, 4);
    return v;
  }
  double f64(std::size_t off) const {
    const std::uint64_t lo = u32(big ? off + 4 : off), hi = u32(big ? off : off + 4);
    const std::uint64_t u = (hi << 32) | lo;
    double v;
    std::memcpy(&v, &u, 8);
    return v;
  }
  double real(std::size_t off, int bytes) const { return bytes == 8 ? f64(off) : f32(off); }
};

void putU32(std::string& out, std::uint32_t u) {
  for (int s = 0; s < 32; s += 8) out.push_back(static_cast<char>((u >> s) & 0xffu));
}
void putI32(std::string& out, std::int32_t v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  putU32(out, u);
}
void putF64(std::string& out, double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, 8);
  for (int s = 0; s < 64; s += 8) out.push_back(static_cast<char>((u >> s) & 0xffu));
}

// ---------------------------------------------------------------------------------------------
// Header interpretation shared by the Formatted and Binary readers

struct Layout {
  bool multi = true;  // the block count precedes the dims
  int dimc = 3;       // coordinates per node in the file (2 or 3)
  std::size_t header_items = 0;
  std::vector<Dims> dims;
  bool iblank = false;
  int real_bytes = 8;
};

struct Trial {
  Layout layout;
  int stage = 0;  // 0: no usable block count, 1: dims invalid, 2: header valid, 3: whole file fits
  std::string error;
  bool usable = false;            // Binary: every block has ni >= 2 and nj >= 2
  bool reals_look_right = false;  // Binary: the first values after the header look like coordinates
  std::size_t mismatch = SIZE_MAX;  // Formatted: how many values the file is off from this shape's sizes
};

// Candidate header shapes in order of preference when several fit.
constexpr std::pair<bool, int> kShapes[4] = {{true, 3}, {false, 3}, {true, 2}, {false, 2}};

// item(i) returns the i-th integer of the file (clamped to a range that cannot overflow);
// count is how many leading items may belong to the header.
template <class Item> Trial parseHeader(bool multi, int dimc, std::size_t count, const Item& item) {
  Trial t;
  t.layout.multi = multi;
  t.layout.dimc = dimc;
  long long nb = 1;
  std::size_t pos = 0;
  if (multi) {
    if (count < 1) {
      t.error = "expected the number of blocks at the start of the file";
      return t;
    }
    nb = item(0);
    pos = 1;
    if (nb < 1) {
      t.error = fmt::format("the number of blocks is {}; expected a positive integer", nb);
      return t;
    }
    if (static_cast<unsigned long long>(nb) > (count - 1) / static_cast<std::size_t>(dimc)) {
      t.error =
          fmt::format("the header announces {} blocks, which need {} grid dimensions, but only {} integers follow", nb,
                      static_cast<unsigned long long>(nb) * static_cast<unsigned>(dimc), count - 1);
      return t;
    }
  } else if (count < static_cast<std::size_t>(dimc)) {
    t.error =
        fmt::format("expected the grid dimensions ({}) at the start of the file", dimc == 2 ? "ni nj" : "ni nj nk");
    return t;
  }
  t.stage = 1;
  t.layout.header_items = pos + static_cast<std::size_t>(nb) * static_cast<std::size_t>(dimc);
  t.layout.dims.reserve(static_cast<std::size_t>(nb));
  for (long long b = 0; b < nb; ++b) {
    std::array<long long, 3> raw{1, 1, 1};
    bool ok = true;
    for (int a = 0; a < dimc; ++a) {
      raw[a] = item(pos + static_cast<std::size_t>(b) * dimc + a);
      ok = ok && raw[a] >= 1 && raw[a] <= INT_MAX;
    }
    if (!ok) {
      t.error = dimc == 2
                    ? fmt::format("block {} has dimensions {}x{}; expected positive integers", b + 1, raw[0], raw[1])
                    : fmt::format("block {} has dimensions {}x{}x{}; expected positive integers", b + 1, raw[0], raw[1],
                                  raw[2]);
      return t;
    }
    t.layout.dims.push_back({static_cast<int>(raw[0]), static_cast<int>(raw[1]), static_cast<int>(raw[2])});
  }
  t.stage = 2;
  return t;
}

// Sum over blocks of points * per_point (saturating).
std::size_t totalSize(const Layout& l, std::size_t per_point) {
  std::size_t s = 0;
  for (const Dims& d : l.dims) s = satAdd(s, satMul(pointCount(d), per_point));
  return s;
}

// Builds the block list once the layout is known. get(b, c, p) returns coordinate c of point p
// of block b (b 0-based).
template <class Get>
std::vector<StructuredBlock> buildBlocks(const std::string& path, const Layout& l, const Get& get) {
  std::vector<StructuredBlock> blocks;
  blocks.reserve(l.dims.size());
  for (std::size_t b = 0; b < l.dims.size(); ++b) {
    const Dims& d = l.dims[b];
    if (d[0] < 2 || d[1] < 2)
      fail(path,
           fmt::format("block {} has dimensions {}; aeromol needs ni >= 2 and nj >= 2", b + 1, dimsText(d, l.dimc)));
    StructuredBlock blk(d[0], d[1], d[2]);
    auto& X = blk.nodes();
    for (int c = 0; c < l.dimc; ++c)
      for (std::size_t p = 0; p < X.size(); ++p) {
        const double v = get(b, c, p);
        if (!std::isfinite(v)) {
          const std::size_t i = p % d[0], j = (p / d[0]) % d[1], k = p / (static_cast<std::size_t>(d[0]) * d[1]);
          fail(path,
               fmt::format("block {}: {} coordinate of node (i={}, j={}, k={}) (1-based) is {}; expected a finite "
                           "number",
                           b + 1, "xyz"[c], i + 1, j + 1, k + 1, v));
        }
        X[p][c] = v;
      }
    blocks.push_back(std::move(blk));
  }
  return blocks;
}

// ---------------------------------------------------------------------------------------------
// Formatted (ASCII)

bool looksLikeText(const std::string& s) {
  for (const char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if ((c < 0x20 || c >= 0x7f) && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v') return false;
  }
  return true;
}

bool isSeparator(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v' || c == ',';
}

struct TextValues {
  std::vector<double> v;
  std::size_t leading_ints = 0;  // number of leading tokens written as integers (header candidates)
  std::string cut_token;         // an unparsable number fragment ending the file (cut-off file)
  std::size_t cut_line = 0;
};

bool isNumberChar(char c) {
  return (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E' || c == 'd' || c == 'D';
}

// Parses a number token; returns false if it is not a number. Sets is_int for integer syntax.
bool parseNumber(std::string_view tok, double& value, bool& is_int, bool& out_of_range) {
  out_of_range = false;
  if (tok.empty() || tok.size() > 80) return false;
  char buf[96];
  std::size_t n = 0;
  std::size_t start = 0;
  if (tok[0] == '+') start = 1;
  if (start < tok.size() && tok[start] == '+') return false;
  is_int = true;
  std::size_t digits = 0;
  for (std::size_t i = start; i < tok.size(); ++i) {
    char c = tok[i];
    if (c >= '0' && c <= '9')
      ++digits;
    else if (!(c == '-' && i == start))
      is_int = false;
    if (c == 'd' || c == 'D') c = 'e';  // Fortran double-precision exponent
    buf[n++] = c;
  }
  is_int = is_int && digits > 0;
  const auto r = std::from_chars(buf, buf + n, value, std::chars_format::general);
  if (r.ptr != buf + n) return false;
  if (r.ec == std::errc::result_out_of_range) {
    out_of_range = true;
    return false;
  }
  return r.ec == std::errc();
}

TextValues tokenize(const std::string& path, const std::string& s) {
  TextValues t;
  t.v.reserve(s.size() / 8);
  std::size_t line = 1;
  bool leading = true;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (isSeparator(c)) {
      if (c == '\n') ++line;
      ++i;
      continue;
    }
    const std::size_t b = i;
    while (i < s.size() && !isSeparator(s[i])) ++i;
    const std::string_view tok(s.data() + b, i - b);
    double value = 0.0;
    bool is_int = false, out_of_range = false;
    if (!parseNumber(tok, value, is_int, out_of_range)) {
      // A file cut off in the middle of a number: let the size check report the truncation.
      if (i == s.size() && !out_of_range && std::all_of(tok.begin(), tok.end(), isNumberChar)) {
        t.cut_token = std::string(tok.substr(0, 40));
        t.cut_line = line;
        break;
      }
      const std::string shown = tok.size() > 40 ? std::string(tok.substr(0, 40)) + "..." : std::string(tok);
      fail(path, fmt::format("line {}: {} '{}' in formatted Plot3D file (value {}); expected a number", line,
                             out_of_range ? "number out of range" : "non-numeric token", shown, t.v.size() + 1));
    }
    if (leading && is_int)
      ++t.leading_ints;
    else
      leading = false;
    t.v.push_back(value);
  }
  return t;
}

std::vector<StructuredBlock> readFormatted(const std::string& path, const std::string& text, Plot3DFileInfo& info) {
  const TextValues tv = tokenize(path, text);
  if (tv.v.empty()) fail(path, "formatted Plot3D file contains no numbers; expected a grid");
  auto item = [&](std::size_t i) {
    const double v = tv.v[i];
    return static_cast<long long>(std::clamp(v, -1e12, 1e12));
  };

  std::vector<Trial> trials;
  for (const auto& [multi, dimc] : kShapes) {
    Trial t = parseHeader(multi, dimc, tv.leading_ints, item);
    if (t.stage == 2) {
      const Layout& l = t.layout;
      const std::size_t avail = tv.v.size() - l.header_items;
      const std::size_t plain = totalSize(l, dimc), with_ib = totalSize(l, dimc + 1);
      auto distance = [](std::size_t a, std::size_t b) { return a > b ? a - b : b - a; };
      t.mismatch = std::min(distance(avail, plain), distance(avail, with_ib));
      if (avail == plain || avail == with_ib) {
        t.layout.iblank = (avail != plain);
        t.stage = 3;
      } else if (avail < plain) {
        std::size_t used = 0;
        for (std::size_t b = 0; b < l.dims.size(); ++b) {
          const std::size_t need = satMul(pointCount(l.dims[b]), dimc);
          if (avail - used < need) {
            t.error = fmt::format("truncated Plot3D file: block {} needs {} points {}, found only {} values", b + 1,
                                  dimsText(l.dims[b], dimc), coordNames(dimc), avail - used);
            break;
          }
          used += need;
        }
      } else if (avail < with_ib) {
        // Between the two sizes: name both readings, the nearer first (one stray value is far more
        // likely than an iblank array cut short).
        const std::size_t extra = avail - plain, missing = with_ib - avail;
        t.error = extra <= missing
                      ? fmt::format("inconsistent Plot3D file: found {} values after the header, {} more than the {} "
                                    "coordinates {} of {} block(s) (or {} short of the {} with iblank)",
                                    avail, extra, plain, coordNames(dimc), l.dims.size(), missing, with_ib)
                      : fmt::format("truncated Plot3D file: found {} values after the header, {} short of the {} "
                                    "coordinates and iblank of {} block(s) (or {} more than the {} coordinates {})",
                                    avail, missing, with_ib, l.dims.size(), extra, plain, coordNames(dimc));
      } else {
        t.error = fmt::format(
            "inconsistent Plot3D file: found {} values after the header, expected {} coordinates {} for {} block(s) "
            "(or {} with iblank); {} values too many",
            avail, plain, coordNames(dimc), l.dims.size(), with_ib, avail - with_ib);
      }
    }
    trials.push_back(std::move(t));
  }
  // A header whose integer tokens end exactly where the reals begin is strong evidence for its shape:
  // it wins even over another shape that happens to fit the value count (then the file is reported
  // as broken rather than read in an absurd way). Ties go to the earlier shape in kShapes.
  auto structural = [&](const Trial& t) { return t.stage >= 1 && t.layout.header_items == tv.leading_ints; };
  auto score = [&](const Trial& t) { return (structural(t) ? 10 : 0) + t.stage; };
  // Equal evidence: the shape the value count misses by the least explains a broken file best
  // (one stray value after a 2-D grid is not a truncated 3-D one).
  const Trial* best = &trials[0];
  for (const Trial& t : trials)
    if (score(t) > score(*best) || (score(t) == score(*best) && t.mismatch < best->mismatch)) best = &t;
  if (best->stage != 3) fail(path, best->error);
  if (!tv.cut_token.empty())
    fail(path, fmt::format("line {}: malformed number '{}' at the end of the formatted Plot3D file; expected a number",
                           tv.cut_line, tv.cut_token));

  const Layout& l = best->layout;
  info.format = Plot3DFormat::Formatted;
  info.two_d = l.dimc == 2;
  info.has_block_count = l.multi;
  info.has_iblank = l.iblank;
  info.real_bytes = 0;
  info.big_endian = false;
  std::vector<std::size_t> offset(l.dims.size());
  std::size_t off = l.header_items;
  for (std::size_t b = 0; b < l.dims.size(); ++b) {
    offset[b] = off;
    off += pointCount(l.dims[b]) * (l.dimc + (l.iblank ? 1 : 0));
  }
  return buildBlocks(path, l, [&](std::size_t b, int c, std::size_t p) {
    return tv.v[offset[b] + static_cast<std::size_t>(c) * pointCount(l.dims[b]) + p];
  });
}

// ---------------------------------------------------------------------------------------------
// Fortran unformatted (sequential records)

struct RecordScan {
  std::vector<std::pair<std::size_t, std::size_t>> records;  // (payload offset, length)
  bool complete = false;                                     // the records tile the whole file
  bool truncated = false;  // the record after the last good one runs past the end of the file
  std::size_t truncated_claim = 0, truncated_avail = 0;
  std::string problem;  // a corrupt marker, if any
};

RecordScan scanRecords(const Bytes& by) {
  RecordScan s;
  std::size_t off = 0;
  while (off < by.n) {
    if (by.n - off < 4) {
      s.truncated = true;
      s.truncated_claim = 0;
      s.truncated_avail = by.n - off;
      break;
    }
    const std::size_t len = by.u32(off);
    if (len > by.n - off - 4 || by.n - off - 4 - len < 4) {
      s.truncated = true;
      s.truncated_claim = len;
      s.truncated_avail = std::min(len, by.n - off - 4);
      break;
    }
    if (by.u32(off + 4 + len) != len) {
      s.problem = fmt::format("the end marker of record {} (at byte {}) does not match its start marker ({} bytes)",
                              s.records.size() + 1, off + 4 + len, len);
      break;
    }
    s.records.emplace_back(off + 4, len);
    off += 8 + len;
  }
  s.complete = off == by.n && !s.truncated && s.problem.empty();
  return s;
}

bool plausibleUnformattedStart(const RecordScan& s) {
  if (s.records.empty()) return false;
  const std::size_t l0 = s.records[0].second;
  return l0 == 4 || l0 == 8 || l0 == 12;
}

std::vector<StructuredBlock> readUnformatted(const std::string& path, const Bytes& by, const RecordScan& s,
                                             Plot3DFileInfo& info) {
  const auto& R = s.records;
  // Explains why record r (0-based) is not available.
  auto missing = [&](std::size_t r, const std::string& what) -> std::string {
    if (r == R.size() && !s.problem.empty()) return "corrupt Fortran unformatted Plot3D file: " + s.problem;
    if (r == R.size() && s.truncated)
      return fmt::format("truncated Plot3D file: {}: its Fortran record claims {} bytes, only {} remain", what,
                         s.truncated_claim, s.truncated_avail);
    return fmt::format("truncated Plot3D file: the file ends before {}", what);
  };

  Layout l;
  std::size_t first_block_record = 0;
  long long nb = 1;
  const std::size_t l0 = R[0].second;
  if (l0 == 4) {
    l.multi = true;
    nb = by.i32(R[0].first);
    if (nb < 1) fail(path, fmt::format("the number of blocks is {}; expected a positive integer", nb));
    if (R.size() < 2) fail(path, missing(1, "the grid dimensions"));
    const std::size_t l1 = R[1].second;
    if (l1 == 12 * static_cast<std::size_t>(nb))
      l.dimc = 3;
    else if (l1 == 8 * static_cast<std::size_t>(nb))
      l.dimc = 2;
    else
      fail(path, fmt::format("record 2 has {} bytes; expected {} (ni nj nk) or {} (ni nj) for {} blocks", l1, 12 * nb,
                             8 * nb, nb));
    first_block_record = 2;
  } else if (l0 == 8 || l0 == 12) {
    l.multi = false;
    l.dimc = static_cast<int>(l0 / 4);
    first_block_record = 1;
  } else {
    fail(path, fmt::format(
                   "first Fortran record has {} bytes; expected 4 (number of blocks), 8 (ni nj) or 12 (ni nj nk)", l0));
  }
  const std::size_t dims_off = R[first_block_record - 1].first;
  for (long long b = 0; b < nb; ++b) {
    std::array<long long, 3> raw{1, 1, 1};
    for (int a = 0; a < l.dimc; ++a) raw[a] = by.i32(dims_off + 4 * (static_cast<std::size_t>(b) * l.dimc + a));
    if (raw[0] < 1 || raw[1] < 1 || raw[2] < 1)
      fail(path, l.dimc == 2
                     ? fmt::format("block {} has dimensions {}x{}; expected positive integers", b + 1, raw[0], raw[1])
                     : fmt::format("block {} has dimensions {}x{}x{}; expected positive integers", b + 1, raw[0],
                                   raw[1], raw[2]));
    l.dims.push_back({static_cast<int>(raw[0]), static_cast<int>(raw[1]), static_cast<int>(raw[2])});
  }

  // Per block: which precision / iblank combination matches the record length.
  std::vector<std::size_t> offset(l.dims.size());
  std::vector<int> prec(l.dims.size());
  bool any_iblank = false;
  for (std::size_t b = 0; b < l.dims.size(); ++b) {
    const std::size_t npts = pointCount(l.dims[b]);
    const std::size_t r = first_block_record + b;
    const std::string what =
        fmt::format("block {} needs {} points {}", b + 1, dimsText(l.dims[b], l.dimc), coordNames(l.dimc));
    const std::size_t dc = static_cast<std::size_t>(l.dimc);
    const std::size_t cand[4] = {satMul(npts, 8 * dc), satMul(npts, 4 * dc), satMul(npts, 8 * dc + 4),
                                 satMul(npts, 4 * dc + 4)};
    if (r >= R.size()) {
      if (r == R.size() && s.truncated) {
        int p = 8;
        for (int c = 0; c < 4; ++c)
          if (s.truncated_claim == cand[c]) p = (c % 2 == 0) ? 8 : 4;
        fail(path,
             fmt::format("truncated Plot3D file: {}, found only {} values (Fortran record of {} bytes cut off "
                         "after {})",
                         what, s.truncated_avail / static_cast<std::size_t>(p), s.truncated_claim, s.truncated_avail));
      }
      if (r == R.size() && !s.problem.empty()) fail(path, "corrupt Fortran unformatted Plot3D file: " + s.problem);
      fail(path, fmt::format("truncated Plot3D file: {}, found only 0 values (the file ends before its record)", what));
    }
    const std::size_t len = R[r].second;
    int match = -1;
    for (int c = 0; c < 4; ++c)
      if (len == cand[c]) match = c;
    if (match < 0)
      fail(path, fmt::format("inconsistent Plot3D file: block {} ({} points {}) has a record of {} bytes; expected {} "
                             "(8-byte reals) or {} (4-byte reals), or {} / {} with iblank",
                             b + 1, dimsText(l.dims[b], l.dimc), coordNames(l.dimc), len, cand[0], cand[1], cand[2],
                             cand[3]));
    prec[b] = (match % 2 == 0) ? 8 : 4;
    any_iblank = any_iblank || match >= 2;
    offset[b] = R[r].first;
  }
  const std::size_t used = first_block_record + l.dims.size();
  if (R.size() > used || !s.complete) {
    if (R.size() > used)
      fail(path,
           fmt::format("inconsistent Plot3D file: {} unexpected Fortran record(s) after the last block (block {})",
                       R.size() - used, l.dims.size()));
    fail(path, s.problem.empty()
                   ? fmt::format("inconsistent Plot3D file: {} unexpected bytes after the last block (block {})",
                                 by.n - (R.back().first + R.back().second + 4), l.dims.size())
                   : "corrupt Fortran unformatted Plot3D file: " + s.problem);
  }

  info.format = Plot3DFormat::Unformatted;
  info.two_d = l.dimc == 2;
  info.has_block_count = l.multi;
  info.has_iblank = any_iblank;
  info.real_bytes = prec.empty() ? 8 : prec[0];
  info.big_endian = by.big;
  return buildBlocks(path, l, [&](std::size_t b, int c, std::size_t p) {
    const std::size_t idx = static_cast<std::size_t>(c) * pointCount(l.dims[b]) + p;
    return by.real(offset[b] + idx * static_cast<std::size_t>(prec[b]), prec[b]);
  });
}

// ---------------------------------------------------------------------------------------------
// Binary (C stream)

// Whether the first few values from byte off on read as ordinary coordinates (zero, or finite with
// a magnitude between 1e-30 and 1e30) as 8-byte or as 4-byte reals. Small integers misread as
// reals are denormals, so this tells a header that ends too early.
bool realsLookRight(const Bytes& by, std::size_t off) {
  for (const int p : {8, 4}) {
    bool ok = true;
    for (std::size_t q = 0; q < 4 && off + (q + 1) * p <= by.n; ++q) {
      const double v = std::abs(by.real(off + q * p, p));
      ok = ok && (v == 0.0 || (v > 1e-30 && v < 1e30));
    }
    if (ok) return true;
  }
  return false;
}

// Returns the best trial: stage 3 when the file size matches a layout exactly.
Trial tryBinary(const Bytes& by) {
  auto item = [&](std::size_t i) { return static_cast<long long>(by.i32(4 * i)); };
  std::vector<Trial> trials;
  for (const auto& [multi, dimc] : kShapes) {
    Trial t = parseHeader(multi, dimc, by.n / 4, item);
    if (t.stage == 2) {
      Layout& l = t.layout;
      const std::size_t data = by.n - 4 * l.header_items;
      const std::size_t dc = static_cast<std::size_t>(dimc);
      const std::size_t t8 = totalSize(l, 8 * dc), t4 = totalSize(l, 4 * dc);
      const std::size_t t8i = totalSize(l, 8 * dc + 4), t4i = totalSize(l, 4 * dc + 4);
      // Dimensions read from coordinate bytes are typically absurd: a header needing more than
      // 64 times the file size (even as 4-byte reals) is not taken as a header at all.
      if (t4 / 64 > by.n) {
        t.stage = 1;
        t.error = fmt::format(
            "the leading integers would describe {} block(s) of {} grid points, far more than the {} "
            "bytes of the file hold",
            l.dims.size(), totalSize(l, 1), by.n);
        trials.push_back(std::move(t));
        continue;
      }
      t.usable = std::all_of(l.dims.begin(), l.dims.end(), [](const Dims& d) { return d[0] >= 2 && d[1] >= 2; });
      t.reals_look_right = realsLookRight(by, 4 * l.header_items);
      if (data == t8 || data == t4 || data == t8i || data == t4i) {
        l.real_bytes = (data == t8 || data == t8i) ? 8 : 4;
        l.iblank = (data == t8i || data == t4i);
        t.stage = 3;
        trials.push_back(std::move(t));
        continue;
      }
      if (data < t8 && !(data > t4 && data < t4i)) {
        // The precision of a cut-off binary file is unknown; report in terms of 8-byte reals.
        std::size_t used = 0;
        for (std::size_t b = 0; b < l.dims.size(); ++b) {
          const std::size_t need = satMul(pointCount(l.dims[b]), dc * 8);
          if (data - used < need) {
            t.error = fmt::format(
                "truncated Plot3D file: block {} needs {} points {}, found only {} values (binary "
                "file of {} data bytes, assuming 8-byte reals; complete: {} bytes, or {} with 4-byte "
                "reals)",
                b + 1, dimsText(l.dims[b], dimc), coordNames(dimc), (data - used) / 8, data, t8, t4);
            break;
          }
          used += need;
        }
      }
      if (t.error.empty())
        t.error = fmt::format(
            "inconsistent Plot3D file: {} bytes of grid data after the header of {} block(s) {}; expected {} (8-byte "
            "reals) or {} (4-byte reals), or {} / {} with iblank",
            data, l.dims.size(), coordNames(dimc), t8, t4, t8i, t4i);
    }
    trials.push_back(std::move(t));
  }
  // An exact fit wins. Otherwise, for the diagnosis: the most complete header. In both cases,
  // among valid headers prefer one after which the bytes read
  // as ordinary reals (header integers misread as reals give denormals), then dimensions aeromol
  // can use (ni, nj >= 2), then the order of kShapes.
  auto rank = [](const Trial& t) { return t.stage * 4 + (t.stage >= 2 ? 2 * t.reals_look_right + t.usable : 0); };
  const Trial* best = &trials[0];
  for (const Trial& t : trials)
    if (rank(t) > rank(*best)) best = &t;
  Trial r = *best;
  const std::string what = fmt::format(
      "not a recognizable Plot3D grid file ({} bytes: not text, not Fortran unformatted records, and no binary layout "
      "fits)",
      by.n);
  if (r.stage == 0)
    r.error = what;
  else if (r.stage == 1)
    r.error = what + ": " + r.error;
  return r;
}

// ---------------------------------------------------------------------------------------------
// Writing

void checkBlocks(const std::string& path, const std::vector<StructuredBlock>& blocks, bool two_d) {
  if (blocks.empty()) fail(path, "cannot write a Plot3D file without blocks");
  if (blocks.size() > static_cast<std::size_t>(INT32_MAX)) fail(path, "too many blocks for a Plot3D file");
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const auto& blk = blocks[b];
    const auto& d = blk.dims();
    if (d[0] < 1 || d[1] < 1 || d[2] < 1 || blk.nodeCount() != pointCount(d))
      fail(path, fmt::format("cannot write block {}: dimensions {}x{}x{} do not match its {} nodes", b + 1, d[0], d[1],
                             d[2], blk.nodeCount()));
    if (two_d && d[2] != 1)
      fail(path, fmt::format("cannot write block {} ({}x{}x{}) as a 2-D Plot3D file: expected nk == 1", b + 1, d[0],
                             d[1], d[2]));
    for (std::size_t p = 0; p < blk.nodeCount(); ++p)
      for (int c = 0; c < 3; ++c)
        if (!std::isfinite(blk.nodes()[p][c]))
          fail(path, fmt::format("cannot write block {}: node {} has a non-finite coordinate", b + 1, p));
  }
}

}  // namespace

std::vector<StructuredBlock> readPlot3D(const std::string& path) {
  Plot3DFileInfo info;
  return readPlot3D(path, info);
}

std::vector<StructuredBlock> readPlot3D(const std::string& path, Plot3DFileInfo& info) {
  const std::string data = readWholeFile(path);
  if (data.empty()) fail(path, "empty file; expected a Plot3D grid");
  if (looksLikeText(data)) return readFormatted(path, data, info);

  Bytes by{reinterpret_cast<const unsigned char*>(data.data()), data.size(), false};
  Bytes be = by;
  be.big = true;
  const RecordScan sl = scanRecords(by), sb = scanRecords(be);
  if (sl.complete && plausibleUnformattedStart(sl)) return readUnformatted(path, by, sl, info);
  if (sb.complete && plausibleUnformattedStart(sb)) return readUnformatted(path, be, sb, info);

  const Trial bin = tryBinary(by);
  if (bin.stage == 3) {
    const Layout& l = bin.layout;
    info.format = Plot3DFormat::Binary;
    info.two_d = l.dimc == 2;
    info.has_block_count = l.multi;
    info.has_iblank = l.iblank;
    info.real_bytes = l.real_bytes;
    info.big_endian = false;
    std::vector<std::size_t> offset(l.dims.size());
    std::size_t off = 4 * l.header_items;
    const std::size_t per_point = static_cast<std::size_t>(l.dimc * l.real_bytes + (l.iblank ? 4 : 0));
    for (std::size_t b = 0; b < l.dims.size(); ++b) {
      offset[b] = off;
      off += pointCount(l.dims[b]) * per_point;
    }
    return buildBlocks(path, l, [&](std::size_t b, int c, std::size_t p) {
      const std::size_t idx = static_cast<std::size_t>(c) * pointCount(l.dims[b]) + p;
      return by.real(offset[b] + idx * static_cast<std::size_t>(l.real_bytes), l.real_bytes);
    });
  }
  // Not a consistent file. If it starts like Fortran records, report the problem in those terms.
  if (plausibleUnformattedStart(sl)) return readUnformatted(path, by, sl, info);
  if (plausibleUnformattedStart(sb)) return readUnformatted(path, be, sb, info);
  fail(path, bin.error);
}

void writePlot3D(const std::string& path, const std::vector<StructuredBlock>& blocks, Plot3DFormat format, bool two_d) {
  checkBlocks(path, blocks, two_d);
  const int dimc = two_d ? 2 : 3;
  std::string out;
  if (format == Plot3DFormat::Formatted) {
    fmt::memory_buffer buf;
    fmt::format_to(std::back_inserter(buf), "{}\n", blocks.size());
    for (const auto& b : blocks) {
      if (two_d)
        fmt::format_to(std::back_inserter(buf), "{} {}\n", b.ni(), b.nj());
      else
        fmt::format_to(std::back_inserter(buf), "{} {} {}\n", b.ni(), b.nj(), b.nk());
    }
    for (const auto& b : blocks)
      for (int c = 0; c < dimc; ++c) {
        const auto& X = b.nodes();
        for (std::size_t p = 0; p < X.size(); ++p) {
          // 17 significant digits: reads back to the identical double.
          fmt::format_to(std::back_inserter(buf), "{:.16e}", X[p][c]);
          buf.push_back((p % 4 == 3 || p + 1 == X.size()) ? '\n' : ' ');
        }
      }
    out.assign(buf.data(), buf.size());
  } else {
    const bool records = format == Plot3DFormat::Unformatted;
    auto beginRecord = [&](std::size_t bytes) {
      if (!records) return;
      if (bytes > static_cast<std::size_t>(INT32_MAX))
        fail(path, fmt::format("cannot write a Fortran record of {} bytes (limit 2^31-1)", bytes));
      putU32(out, static_cast<std::uint32_t>(bytes));
    };
    auto endRecord = beginRecord;
    std::size_t total = 0;
    for (const auto& b : blocks) total += b.nodeCount() * dimc * 8 + 8;
    out.reserve(total + blocks.size() * 12 + 16);
    beginRecord(4);
    putI32(out, static_cast<std::int32_t>(blocks.size()));
    endRecord(4);
    const std::size_t dims_bytes = blocks.size() * 4 * dimc;
    beginRecord(dims_bytes);
    for (const auto& b : blocks)
      for (int a = 0; a < dimc; ++a) putI32(out, b.dims()[a]);
    endRecord(dims_bytes);
    for (const auto& b : blocks) {
      const std::size_t bytes = b.nodeCount() * dimc * 8;
      beginRecord(bytes);
      for (int c = 0; c < dimc; ++c)
        for (const Vec3& x : b.nodes()) putF64(out, x[c]);
      endRecord(bytes);
    }
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) fail(path, fmt::format("cannot open the file for writing ({})", std::strerror(errno)));
  f.write(out.data(), static_cast<std::streamsize>(out.size()));
  f.close();
  if (!f) fail(path, fmt::format("error while writing {} bytes of the Plot3D file", out.size()));
}

StructuredBlock planarSliceFromCfl3d2D(const StructuredBlock& b, const std::string& source) {
  const auto& d = b.dims();
  const std::string name =
      fmt::format("{}: block {}x{}x{}", source.empty() ? "planarSliceFromCfl3d2D" : source, d[0], d[1], d[2]);
  const char* dirname = "ijk";
  if (b.nodeCount() == 0 || b.nodeCount() != pointCount(d))
    throw std::runtime_error(name + " is empty or inconsistent");

  // Bounding-box size for the tolerance.
  Vec3 lo = b.nodes()[0], hi = lo;
  for (const Vec3& x : b.nodes())
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], x[c]);
      hi[c] = std::max(hi[c], x[c]);
    }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double tol = 1e-9 * std::max(extent, 1e-300);

  std::string why;
  for (int dir = 0; dir < 3; ++dir) {
    if (d[dir] != 2) continue;
    const int e1 = dir == 0 ? 1 : 0, e2 = dir == 2 ? 1 : 2;  // remaining index directions, in order
    if (d[e1] < 2 || d[e2] < 2) {
      why = fmt::format("the {}-plane has only {}x{} nodes", dirname[dir], d[e1], d[e2]);
      continue;
    }
    auto node = [&](int plane, int a, int c) -> const Vec3& {
      std::array<int, 3> n{};
      n[dir] = plane;
      n[e1] = a;
      n[e2] = c;
      return b.at(n[0], n[1], n[2]);
    };
    // The offset coordinate: the one that differs between the planes at the first node.
    const Vec3& p0 = node(0, 0, 0);
    const Vec3& p1 = node(1, 0, 0);
    int off = -1;
    for (int c = 0; c < 3; ++c)
      if (std::abs(p1[c] - p0[c]) > tol && (off < 0 || std::abs(p1[c] - p0[c]) > std::abs(p1[off] - p0[off]))) off = c;
    if (off < 0) {
      why = fmt::format("the two {}-planes coincide at the first node", dirname[dir]);
      continue;
    }
    const double delta = p1[off] - p0[off];
    bool ok = true;
    for (int c2 = 0; c2 < d[e2] && ok; ++c2)
      for (int a = 0; a < d[e1] && ok; ++a) {
        const Vec3& q0 = node(0, a, c2);
        const Vec3& q1 = node(1, a, c2);
        for (int c = 0; c < 3 && ok; ++c) {
          const double diff = q1[c] - q0[c];
          const double expect = c == off ? delta : 0.0;
          if (std::abs(diff - expect) > tol) {
            ok = false;
            why = fmt::format(
                "the two {}-planes differ by ({:.6g}, {:.6g}, {:.6g}) at {}={}, {}={} (1-based) but by "
                "{:.6g} in {} only at the first node",
                dirname[dir], q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2], dirname[e1], a + 1, dirname[e2], c2 + 1,
                delta, "xyz"[off]);
          }
        }
      }
    if (!ok) continue;
    const int x_from = off == 0 ? 1 : 0, y_from = off == 2 ? 1 : 2;
    StructuredBlock s(d[e1], d[e2], 1);
    for (int c2 = 0; c2 < d[e2]; ++c2)
      for (int a = 0; a < d[e1]; ++a) {
        const Vec3& q = node(0, a, c2);
        s.at(a, c2) = {q[x_from], q[y_from], 0.0};
      }
    return s;
  }
  if (why.empty())
    throw std::runtime_error(name +
                             " has no index direction with exactly 2 nodes; expected a CFL3D 2-D grid (two "
                             "planes offset in one coordinate)");
  throw std::runtime_error(name + " is not a CFL3D 2-D grid: " + why +
                           "; expected two planes offset by a constant in one coordinate");
}

}  // namespace aeromol::mesh
