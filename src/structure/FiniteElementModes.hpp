#pragma once
// Natural modes of a wing from a finite-element model, given at points of its surface, and their
// transfer to the aerodynamic surface by the infinite-plate spline (SurfaceSpline.hpp).
//
// The table (CSV, one header line): point index, x, y, z, then dX, dY, dZ for each mode; x
// chordwise from the root leading edge, y spanwise from the root, z normal to the wing, in the
// file's length unit (AGARD 445.6: metres; models/agard445.6/README.md). aeromol's wing axes are x
// chordwise, y normal and z spanwise, in root chords: (x, y, z)_aeromol = (x, z, y)_file / unit.
#include "structure/ModeShapes.hpp"
#include "structure/SurfaceSpline.hpp"

#include <memory>

#include <string>
#include <vector>

namespace aeromol::structure {

struct FiniteElementModes {
  std::vector<Vec3> points;              // file axes and unit
  std::vector<std::vector<Vec3>> shapes;  // [mode][point], file axes and unit per unit q
  std::size_t modeCount() const { return shapes.size(); }
};

// Reads the table; throws std::runtime_error naming the file and line for anything malformed.
FiniteElementModes readModeTable(const std::string& path);

// The first `modes` modes of a table as a spline in the planform (chordwise, spanwise), built once
// and evaluated at any points: points of the upper and lower surface with the same planform
// position (within 1e-4 of the table's extent) are one site carrying their mean displacement, so
// what is transferred is the mid-surface motion, all three components.
class ModeTransfer {
public:
  ModeTransfer(const FiniteElementModes& fe, std::size_t modes, double file_length_per_root_chord);
  // The modes at `targets` (aeromol axes, root chords), per unit q in root chords.
  ModeShapes at(const std::vector<Vec3>& targets) const;
  std::size_t modeCount() const { return modes_; }

private:
  std::size_t modes_;
  double unit_;
  std::unique_ptr<SurfaceSpline> spline_;
};

// ModeTransfer(fe, modes, unit).at(targets).
ModeShapes interpolateModes(const FiniteElementModes& fe, std::size_t modes, double file_length_per_root_chord,
                            const std::vector<Vec3>& targets);

}  // namespace aeromol::structure
