#pragma once
// Result writers: VTK XML structured grid (.vts, ParaView), CSV tables, JSON documents.
// Every writer throws one line naming the file when it cannot write.
#include "mesh/StructuredBlock.hpp"

#include <nlohmann/json.hpp>
#include <string>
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

class CsvWriter {
public:
  CsvWriter(const std::string& path, const std::vector<std::string>& header);
  void row(const std::vector<double>& values);
  void row(const std::vector<std::string>& cells);  // already formatted (text columns)
  void close();
  ~CsvWriter();

private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::size_t columns_ = 0;
};

void writeJson(const std::string& path, const nlohmann::json& document);

// Creates the directory (and parents); throws naming it if that fails.
void ensureDirectory(const std::string& path);

}  // namespace aeromol::io
