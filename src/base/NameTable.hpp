#pragma once
// The names of an enumerated option, in one table owned by the module that defines the enum: the
// case schema lists the allowed values from it, Setup parses case values with it (an unknown
// value is an error naming the key, never a silent default) and the writers print with it.
// Header-only, below every layer.
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace aeromol {

template <class Enum> class NameTable {
public:
  NameTable(std::initializer_list<std::pair<Enum, const char*>> entries) : entries_(entries) {}

  const char* name(Enum e) const {
    for (const auto& [k, n] : entries_)
      if (k == e) return n;
    return "?";
  }
  // The value named `text`; `what` (e.g. "flow.flux" or "coupling scheme") names it in the error.
  Enum parse(const std::string& text, const std::string& what) const {
    for (const auto& [k, n] : entries_)
      if (text == n) return k;
    throw std::invalid_argument(what + " = '" + text + "': expected one of " + list());
  }
  std::vector<std::string> names() const {
    std::vector<std::string> v;
    for (const auto& e : entries_) v.emplace_back(e.second);
    return v;
  }
  std::string list() const {
    std::string s;
    for (const auto& e : entries_) s += (s.empty() ? "" : ", ") + std::string(e.second);
    return s;
  }
  const std::vector<std::pair<Enum, const char*>>& entries() const { return entries_; }

private:
  std::vector<std::pair<Enum, const char*>> entries_;
};

}  // namespace aeromol
