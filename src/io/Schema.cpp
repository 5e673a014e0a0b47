// The helpers that describe schema keys in text (also used for docs/case-reference.md). The keys
// themselves are in analysis/CaseKeys.cpp, next to the modules whose options they are.
#include "io/Case.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

#include <fmt/format.h>

namespace aeromol::io {

namespace {

std::string formatNumber(double v, ValueType type) {
  if (type == ValueType::Integer && std::nearbyint(v) == v) {
    return fmt::format("{}", static_cast<std::int64_t>(v));
  }
  return fmt::format("{}", v);
}

std::string escapeMarkdownCell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

}  // namespace

const KeyDef* findKeyDef(const Schema& schema, const std::string& key) {
  for (const KeyDef& d : schema) {
    if (d.key == key) return &d;
  }
  return nullptr;
}

bool matchesPattern(const std::string& value, const std::string& pattern) {
  if (pattern.empty()) return true;
  std::size_t begin = 0;
  while (begin <= pattern.size()) {
    const std::size_t end = std::min(pattern.find('|', begin), pattern.size());
    const std::size_t length = end - begin;
    if (value.size() == length) {
      bool match = true;
      for (std::size_t i = 0; i < length && match; ++i) {
        const char p = pattern[begin + i];
        match = p == '#' ? (value[i] >= '0' && value[i] <= '9') : value[i] == p;
      }
      if (match) return true;
    }
    begin = end + 1;
  }
  return false;
}

std::string typeName(ValueType type) {
  switch (type) {
    case ValueType::Boolean:
      return "boolean";
    case ValueType::Integer:
      return "integer";
    case ValueType::Real:
      return "real";
    case ValueType::String:
      return "string";
    case ValueType::RealList:
      return "list of reals";
  }
  return "?";
}

std::string formatValue(const Value& v) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return fmt::format("{}", i); }
    std::string operator()(double d) const {
      if (std::isnan(d)) return "nan";
      if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
      const double magnitude = std::abs(d);
      if (magnitude >= 1e7 || (magnitude != 0.0 && magnitude < 1e-4)) {
        // Shortest exponent form that reads back exactly: 1e+12, 2.5e-06.
        for (int digits = 0; digits < 17; ++digits) {
          const std::string s = fmt::format("{:.{}e}", d, digits);
          if (std::strtod(s.c_str(), nullptr) == d) return s;
        }
        return fmt::format("{:.17e}", d);
      }
      std::string s = fmt::format("{}", d);
      if (s.find_first_of(".eE") == std::string::npos) s += ".0";
      return s;
    }
    std::string operator()(const std::string& s) const {
      std::string out = "\"";
      for (char c : s) {
        const auto u = static_cast<unsigned char>(c);
        switch (c) {
          case '"':
            out += "\\\"";
            break;
          case '\\':
            out += "\\\\";
            break;
          case '\b':
            out += "\\b";
            break;
          case '\t':
            out += "\\t";
            break;
          case '\n':
            out += "\\n";
            break;
          case '\f':
            out += "\\f";
            break;
          case '\r':
            out += "\\r";
            break;
          default:
            if (u < 0x20 || u == 0x7f)
              out += fmt::format("\\u{:04X}", static_cast<unsigned>(u));
            else
              out += c;
        }
      }
      out += '"';
      return out;
    }
    std::string operator()(const std::vector<double>& list) const {
      std::string out = "[";
      for (std::size_t i = 0; i < list.size(); ++i) out += (i == 0 ? "" : ", ") + (*this)(list[i]);
      return out + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

std::string rangeText(const KeyDef& def) {
  std::string lower, upper;
  if (def.min) lower = fmt::format("{} {}", def.min_exclusive ? ">" : ">=", formatNumber(*def.min, def.type));
  if (def.max) upper = fmt::format("{} {}", def.max_exclusive ? "<" : "<=", formatNumber(*def.max, def.type));
  if (!lower.empty() && !upper.empty()) return lower + " and " + upper;
  return lower + upper;
}

std::string caseReferenceMarkdown(const Schema& schema) {
  std::string md;
  md += "# Case file reference\n\n";
  md +=
      "<!-- Generated from src/analysis/CaseKeys.cpp (aeromol::io::caseReferenceMarkdown); do not "
      "edit by hand. -->\n\n";
  md +=
      "A case file is a TOML file with one table per section and `name = value` pairs inside "
      "each (`[flow]` then `mach = 0.8`); deeper nesting is not allowed. Keys that are not given "
      "take the default below. Any key can be overridden on the command line with "
      "`--set section.name=value`, e.g. `--set flow.mach=0.5`. An integer may be given for a "
      "real key, but not a real for an integer key; reals must be finite. A list of reals is a "
      "TOML array of numbers (`reduced_frequencies = [0, 0.125, 0.5]`); on the command line it "
      "is written as comma-separated numbers, with or without brackets "
      "(`--set motion.reduced_frequencies=0,0.25,0.5` or `--set \"motion.reduced_frequencies=[0, 0.25, 0.5]\"`).\n";

  std::string section;
  for (const KeyDef& d : schema) {
    const auto dot = d.key.find('.');
    const std::string sec = d.key.substr(0, dot);
    const std::string name = d.key.substr(dot + 1);
    if (sec != section) {
      section = sec;
      md += fmt::format("\n## `[{}]`\n\n", sec);
      md += "| Key | Type | Default | Allowed | Meaning |\n";
      md += "|-----|------|---------|---------|---------|\n";
    }
    std::vector<std::string> allowed;
    if (d.odd) allowed.push_back("odd");
    if (const std::string r = rangeText(d); !r.empty()) {
      allowed.push_back(d.type == ValueType::RealList ? "each " + r : r);
    }
    if (d.type == ValueType::RealList) {
      const auto count = [](std::size_t n) { return fmt::format("{} value{}", n, n == 1 ? "" : "s"); };
      if (d.max_size && d.min_size > 0) {
        allowed.push_back(fmt::format("{} to {}", d.min_size, count(*d.max_size)));
      } else if (d.max_size) {
        allowed.push_back("at most " + count(*d.max_size));
      } else if (d.min_size > 0) {
        allowed.push_back("at least " + count(d.min_size));
      }
    }
    if (!d.choices.empty()) {
      std::string c;
      for (const auto& choice : d.choices) c += (c.empty() ? "" : ", ") + ("`" + choice + "`");
      allowed.push_back(c);
    }
    if (!d.pattern_hint.empty()) allowed.push_back(d.pattern_hint);
    std::string allowed_text;
    for (const auto& a : allowed) allowed_text += (allowed_text.empty() ? "" : "; ") + a;
    if (allowed_text.empty()) allowed_text = "any";
    md += fmt::format("| `{}` | {} | `{}` | {} | {} |\n", name, typeName(d.type), formatValue(d.default_value),
                      escapeMarkdownCell(allowed_text), escapeMarkdownCell(d.description));
  }
  return md;
}

}  // namespace aeromol::io
