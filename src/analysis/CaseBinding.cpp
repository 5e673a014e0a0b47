#include "analysis/CaseBinding.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <map>
#include <stdexcept>

#ifndef AEROMOL_VERSION
#define AEROMOL_VERSION "unknown"
#endif

namespace aeromol::analysis {

namespace {

std::map<std::string, std::string> parseBound(const std::string& text) {
  std::map<std::string, std::string> m;
  std::size_t at = 0;
  while (at < text.size()) {
    const auto end = std::min(text.find('\n', at), text.size());
    const std::string line = text.substr(at, end - at);
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) m[line.substr(0, eq)] = line.substr(eq + 3);
    at = end + 1;
  }
  return m;
}

}  // namespace

std::string boundCaseValues(const io::Case& c, const ContinuationRule& rule) {
  const auto j = c.toJson();
  std::string s;
  for (const auto& d : c.schema()) {
    if (rule.may_change(d.key)) continue;
    const auto dot = d.key.find('.');
    s += d.key + " = " + j[d.key.substr(0, dot)][d.key.substr(dot + 1)].dump() + "\n";
  }
  return s;
}

void requireSameCase(const io::CheckpointReader& r, const io::Case& c, const ContinuationRule& rule) {
  if (!r.has("case_values"))
    throw std::runtime_error(r.path() + ": checkpoint does not record its case (written by an older aeromol)");
  const auto then = parseBound(r.text("case_values")), now = parseBound(boundCaseValues(c, rule));
  for (const auto& [key, value] : now) {
    const auto it = then.find(key);
    if (it == then.end()) {
      if (!c.isSet(key)) continue;
      throw std::runtime_error(fmt::format("{}: checkpoint was written before {} existed; the case sets it to {}: "
                                           "a restart continues the same case",
                                           r.path(), key, value));
    }
    if (it->second != value)
      throw std::runtime_error(fmt::format("{}: checkpoint was written with {} = {}, {} has {}: a restart continues the "
                                           "same case ({})",
                                           r.path(), key, it->second, c.source(), value, rule.may_change_text));
  }
}

std::int64_t meshHash(const mesh::StructuredBlock& b) {
  std::string bytes(reinterpret_cast<const char*>(b.nodes().data()), b.nodes().size() * sizeof(mesh::Vec3));
  return static_cast<std::int64_t>(io::fnv1a64(bytes));
}

void writeCaseBinding(io::CheckpointWriter& w, const io::Case& c, const mesh::StructuredBlock& b,
                      const ContinuationRule& rule) {
  w.text("aeromol_version", AEROMOL_VERSION);
  w.text("case_values", boundCaseValues(c, rule));
  w.integer("mesh_hash", meshHash(b));
}

void requireSameRun(const io::CheckpointReader& r, const io::Case& c, const mesh::StructuredBlock& b,
                    const ContinuationRule& rule) {
  requireSameCase(r, c, rule);
  if (r.integer("mesh_hash") != meshHash(b))
    throw std::runtime_error(r.path() + ": checkpoint was written on another mesh (the node coordinates "
                             "differ; mesh.file changed?)");
  if (r.has("aeromol_version") && r.text("aeromol_version") != AEROMOL_VERSION)
    fmt::print(stderr, "aeromol: warning: {} was written by aeromol {}, this is {}\n", r.path(),
               r.text("aeromol_version"), AEROMOL_VERSION);
}

}  // namespace aeromol::analysis
