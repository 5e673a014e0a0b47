#pragma once
// Reading and writing Plot3D whole-grid files (x, y, z only; no iblank, no q files).
//
// Layout. An optional block-count line, then the node dimensions of every block (ni nj nk, or
// ni nj for 2-D files), then per block all x, then all y, then (3-D files) all z, with i running
// fastest. Three encodings are supported:
//   Formatted    ASCII text, whitespace- (or comma-) separated; Fortran 'D' exponents accepted.
//   Unformatted  Fortran sequential records: each record is framed by a 4-byte little-endian
//                record length before and after it. Records: [nblocks] [all dims] [block 1] ...
//                (one record per block holding x, y[, z]). Big-endian markers are accepted on read.
//   Binary       The same values as a C stream without record markers (little-endian).
// Writing always produces the multi-block form (with the block count) and 8-byte reals.
//
// Reading auto-detects the encoding, 2-D vs 3-D, single-block files without the block count,
// 4- vs 8-byte reals (from the record lengths, or for Binary from the file size) and a trailing
// iblank array per block (accepted when the sizes fit, and ignored). Every failure throws
// std::runtime_error with a one-line message that starts with the file name, e.g.
//   grid.x: truncated Plot3D file: block 1 needs 159x49x1 points (x, y, z), found only 12000 values
//
// 2-D files give blocks with nk == 1 and z == 0. 3-D files with nk == 1 keep the z values read.
// Blocks need ni >= 2 and nj >= 2 (see StructuredBlock).
#include "mesh/StructuredBlock.hpp"

#include <string>
#include <vector>

namespace aeromol::mesh {

enum class Plot3DFormat { Formatted, Unformatted, Binary };

// What readPlot3D found out about a file.
struct Plot3DFileInfo {
  Plot3DFormat format = Plot3DFormat::Formatted;
  bool two_d = false;           // the file holds ni nj and x, y only
  bool has_block_count = true;  // false for the single-block form without the count line
  bool has_iblank = false;      // an iblank array followed the coordinates (and was ignored)
  int real_bytes = 8;           // 4 or 8 for Unformatted/Binary; 0 for Formatted
  bool big_endian = false;      // Unformatted files only
};

std::vector<StructuredBlock> readPlot3D(const std::string& path);
std::vector<StructuredBlock> readPlot3D(const std::string& path, Plot3DFileInfo& info);

// two_d writes "ni nj" and x, y only; every block must then have nk == 1.
// Throws std::runtime_error (naming the file) if the blocks cannot be written.
void writePlot3D(const std::string& path, const std::vector<StructuredBlock>& blocks, Plot3DFormat format,
                 bool two_d = false);

// CFL3D's 2-D form is a 3-D grid two node planes thick, the planes being copies of each other
// offset in a single coordinate (usually idim = 2 with the grid in the x-z plane and y the span).
// Returns the first plane as a 2-D block (nk == 1, z == 0): the two index directions other than the
// two-plane one become i and j (in their original order), and the two coordinates other than the
// offset one become x and y (in their original order: offset in y gives x->x, z->y). The index
// orientation is kept as is, so the result may be left-handed (negative areas); check with
// requirePositiveVolumes. Throws std::runtime_error if b is not such a grid.
// `source` (the file name) starts every error message.
StructuredBlock planarSliceFromCfl3d2D(const StructuredBlock& b, const std::string& source = "");

}  // namespace aeromol::mesh
