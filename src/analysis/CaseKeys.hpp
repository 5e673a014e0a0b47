#pragma once
// aeromol's case schema (every key of docs/case-reference.md) and case reading with it.
#include "io/Case.hpp"

#include <string>
#include <vector>

namespace aeromol::analysis {

const io::Schema& caseSchema();
// Values that are allowed but outside what has been validated: one line each, for stderr.
std::vector<std::string> caseWarnings(const io::Case& c);
io::Case readCase(const std::string& path, const std::vector<std::string>& overrides = {});
io::Case readCaseString(const std::string& toml_text, const std::string& source_name,
                        const std::vector<std::string>& overrides = {});

}  // namespace aeromol::analysis
