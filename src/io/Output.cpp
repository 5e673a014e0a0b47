#include "io/Output.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/file.h>
#include <iterator>
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace aeromol::io {

void ensureDirectory(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create output directory ({})", path, ec.message()));
}

namespace {

std::string reason() { return std::strerror(errno); }

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& content, bool sync) {
  writeFileAtomically(path, std::vector<std::string_view>{content}, sync);
}

void writeFileAtomically(const std::string& path, const std::vector<std::string_view>& pieces, bool sync) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw IoError(fmt::format("{}: cannot open for writing ({})", path, reason()));
  auto fail = [&](const char* what) {
    const std::string why = reason();
    ::close(fd);
    ::unlink(tmp.c_str());
    throw IoError(fmt::format("{}: {} failed ({})", path, what, why));
  };
  for (const std::string_view piece : pieces) {
    const char* p = piece.data();
    std::size_t left = piece.size();
    while (left > 0) {
      const ssize_t n = ::write(fd, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        fail("writing");
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  if (sync && ::fsync(fd) != 0) fail("flushing");
  if (::close(fd) != 0) {
    const std::string why = reason();
    ::unlink(tmp.c_str());
    throw IoError(fmt::format("{}: closing failed ({})", path, why));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = reason();
    ::unlink(tmp.c_str());
    throw IoError(fmt::format("{}: cannot replace the file ({})", path, why));
  }
}

OutputLock::OutputLock(const std::string& dir) {
  const std::string path = dir + "/.aeromol.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(fmt::format("{}: cannot create the output lock ({})", path, reason()));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {0};
    const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    std::string who = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : std::string("?");
    while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
    throw std::invalid_argument(fmt::format("{}: the output folder is in use by another aeromol run (PID {}); "
                                            "give this run another --out", dir, who));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size()))
    throw IoError(fmt::format("{}: cannot write the output lock ({})", path, reason()));
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

void writeVtkStructuredGrid(const std::string& path, const mesh::StructuredBlock& block,
                            const std::vector<CellField>& fields) {
  fmt::memory_buffer f;
  const int ni = block.ni(), nj = block.nj(), nk = block.nk();
  const std::string extent = fmt::format("0 {} 0 {} 0 {}", ni - 1, nj - 1, nk - 1);
  fmt::format_to(std::back_inserter(f),
                 "<?xml version=\"1.0\"?>\n<VTKFile type=\"StructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
  fmt::format_to(std::back_inserter(f), "<StructuredGrid WholeExtent=\"{}\">\n<Piece Extent=\"{}\">\n", extent, extent);
  fmt::format_to(std::back_inserter(f), "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (const auto& p : block.nodes()) fmt::format_to(std::back_inserter(f), "{:.15g} {:.15g} {:.15g}\n", p[0], p[1], p[2]);
  fmt::format_to(std::back_inserter(f), "</DataArray>\n</Points>\n<CellData>\n");
  for (const auto& fld : fields) {
    fmt::format_to(std::back_inserter(f), "<DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n",
                   fld.name, fld.components);
    for (std::size_t i = 0; i < fld.values.size(); ++i)
      fmt::format_to(std::back_inserter(f), "{:.12g}{}", fld.values[i], (i + 1) % fld.components == 0 ? "\n" : " ");
    fmt::format_to(std::back_inserter(f), "</DataArray>\n");
  }
  fmt::format_to(std::back_inserter(f), "</CellData>\n</Piece>\n</StructuredGrid>\n</VTKFile>\n");
  writeFileAtomically(path, fmt::to_string(f));
}

void writePvdCollection(const std::string& path, const std::vector<std::pair<double, std::string>>& entries) {
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, file] : entries)
    out += fmt::format("<DataSet timestep=\"{:.12g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, file);
  out += "</Collection>\n</VTKFile>\n";
  writeFileAtomically(path, out);
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header)
    : path_(path), columns_(header.size()) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw IoError(fmt::format("{}: cannot open for writing ({})", path, reason()));
  std::string line;
  for (std::size_t i = 0; i < header.size(); ++i) line += header[i] + (i + 1 < header.size() ? "," : "\n");
  put(line);
}

void CsvWriter::put(const std::string& line) {
  if (std::fputs(line.c_str(), file_) < 0 || std::fflush(file_) != 0 || std::ferror(file_)) {
    const std::string why = reason();
    std::fclose(file_);
    file_ = nullptr;
    throw IoError(fmt::format("{}: writing failed ({})", path_, why));
  }
}

void CsvWriter::row(const std::vector<double>& values) {
  if (values.size() != columns_)
    throw std::logic_error(fmt::format("{}: row has {} values, header {}", path_, values.size(), columns_));
  std::string line;
  for (std::size_t i = 0; i < values.size(); ++i)
    line += fmt::format("{:.12g}{}", values[i], i + 1 < values.size() ? "," : "\n");
  put(line);  // flushed: histories of long runs can be watched while they grow
}

void CsvWriter::row(const std::vector<std::string>& cells) {
  if (cells.size() != columns_)
    throw std::logic_error(fmt::format("{}: row has {} cells, header {}", path_, cells.size(), columns_));
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) line += cells[i] + (i + 1 < cells.size() ? "," : "\n");
  put(line);
}

void CsvWriter::close() {
  if (file_ && std::fclose(file_) != 0) {
    file_ = nullptr;
    throw IoError(fmt::format("{}: closing failed ({})", path_, reason()));
  }
  file_ = nullptr;
}

CsvWriter::~CsvWriter() {
  if (file_) std::fclose(file_);
}

void writeJson(const std::string& path, const nlohmann::json& document) {
  writeFileAtomically(path, document.dump(2) + "\n");
}

std::vector<std::vector<double>> readCsvColumns(const std::string& path, const std::vector<std::string>& columns) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    return cells;
  };
  std::string line;
  if (!std::getline(f, line)) throw std::runtime_error(path + ": empty file");
  const auto header = split(line);
  std::vector<std::size_t> idx;
  for (const auto& name : columns) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error(path + ": no column '" + name + "'");
    idx.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  std::vector<std::vector<double>> out(columns.size());
  for (std::size_t ln = 2; std::getline(f, line); ++ln) {
    if (line.empty()) continue;
    const auto cells = split(line);
    for (std::size_t c = 0; c < idx.size(); ++c) {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = idx[c] < cells.size() ? std::stod(cells[idx[c]], &used) : 0.0;
      } catch (...) {
        used = 0;
      }
      if (idx[c] >= cells.size() || used != cells[idx[c]].size())
        throw std::runtime_error(fmt::format("{}:{}: column '{}' is not a number", path, ln, columns[c]));
      out[c].push_back(v);
    }
  }
  return out;
}

std::size_t peakResidentBytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return static_cast<std::size_t>(std::stoull(line.substr(6))) * 1024;  // kB
  return 0;
}

}  // namespace aeromol::io
