#pragma once
// Result writers: VTK XML structured grid (.vts, ParaView), CSV tables, JSON documents.
// Every writer throws one line naming the file when it cannot write.
#include "mesh/StructuredBlock.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace aeromol::io {

struct CellField {
  std::string name;
  int components = 1;          // 1 (scalar) or 3 (vector)
  std::vector<double> values;  // cell-major, components per cell
};

// Writes the block's nodes and cell-centred fields (cells in i-fastest order, as BlockMetrics).
void writeVtkStructuredGrid(const std::string& path, const mesh::StructuredBlock& block,
                            const std::vector<CellField>& fields);

// Collection file (.pvd) listing (time, file) pairs for ParaView.
void writePvdCollection(const std::string& path, const std::vector<std::pair<double, std::string>>& entries);

// Reads the named columns of a CSV file with a header row (numbers only). Throws naming the file,
// and the column or line, if a column is missing or a value is not a number.
std::vector<std::vector<double>> readCsvColumns(const std::string& path, const std::vector<std::string>& columns);

// An output that could not be written (disk full, no permission, ...): the message names the file
// and the system's reason. The command line exits with 3 on it (README).
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Writes `content` to path.tmp, checks every write and the close, then renames it to path: a file
// is whole or absent. `sync`: also flush it to disk before the rename (checkpoints). Throws IoError.
void writeFileAtomically(const std::string& path, const std::string& content, bool sync = false);
// The same for content in pieces, written one after the other (no copy of the whole in memory).
void writeFileAtomically(const std::string& path, const std::vector<std::string_view>& pieces, bool sync = false);

// One run per output folder: an exclusive lock (flock) on DIR/.aeromol.lock, which holds the PID of
// the run that has it. A second run into the same folder is refused (CaseError-like one line, exit
// 1) while the first lives; the lock ends with the process, also when it is killed.
class OutputLock {
public:
  explicit OutputLock(const std::string& dir);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

private:
  int fd_ = -1;
};

// A table written row by row to its final name (long histories can be watched while they grow);
// every row is flushed and checked, so a full disk is an IoError naming the file, not an empty
// file and exit 0.
class CsvWriter {
public:
  CsvWriter(const std::string& path, const std::vector<std::string>& header);
  void row(const std::vector<double>& values);
  void row(const std::vector<std::string>& cells);  // already formatted (text columns)
  void close();
  ~CsvWriter();

private:
  void put(const std::string& line);
  std::string path_;
  std::FILE* file_ = nullptr;
  std::size_t columns_ = 0;
};

void writeJson(const std::string& path, const nlohmann::json& document);

// Creates the directory (and parents); throws naming it if that fails.
void ensureDirectory(const std::string& path);

// The peak resident memory of this process so far in bytes (Linux VmHWM), for the statistics of
// an analysis' output: on the 3-D wing memory, not time, decides what fits. 0 where unknown.
std::size_t peakResidentBytes();

}  // namespace aeromol::io
