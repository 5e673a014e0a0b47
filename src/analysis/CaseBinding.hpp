#pragma once
// What binds a checkpoint to its case: every key a continuation may not change, written into the
// checkpoint as "section.key = value" lines, and the mesh's node coordinates as a hash. A run that
// continues from a checkpoint (aeromol run --restart, aeromol flutter --restart) refuses one of
// another case with one line naming the first key that differs.
#include "io/Case.hpp"
#include "io/Checkpoint.hpp"
#include "mesh/StructuredBlock.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace aeromol::analysis {

struct ContinuationRule {
  std::function<bool(const std::string& key)> may_change;
  std::string may_change_text;  // for the error: "only ... may change"
};

// "section.key = value" per line for every key that binds a checkpoint, in schema order.
std::string boundCaseValues(const io::Case& c, const ContinuationRule& rule);

// The checkpoint must continue this case: the first bound key whose value differs is named. A key
// the checkpoint does not know (added to aeromol since) must hold its default.
void requireSameCase(const io::CheckpointReader& r, const io::Case& c, const ContinuationRule& rule);

// FNV-1a of the mesh's node coordinates: a grid file changed under the same name is caught too.
std::int64_t meshHash(const mesh::StructuredBlock& b);

// The sections that bind a checkpoint: the aeromol version, the bound case values and the mesh hash.
void writeCaseBinding(io::CheckpointWriter& w, const io::Case& c, const mesh::StructuredBlock& b,
                      const ContinuationRule& rule);
// The checkpoint continues this case on this mesh (requireSameCase and the mesh hash; throws
// naming the file); another aeromol version is a warning on stderr.
void requireSameRun(const io::CheckpointReader& r, const io::Case& c, const mesh::StructuredBlock& b,
                    const ContinuationRule& rule);

}  // namespace aeromol::analysis
