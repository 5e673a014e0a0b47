// Reading, validating, overriding and writing case files against a schema (helpers in Schema.cpp).
#include "io/Case.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <tuple>
#include <utility>

#include <fmt/format.h>
#include <toml++/toml.h>

namespace aeromol::io {

namespace {

// ---------------------------------------------------------------------------------------------
// Text helpers

// Collapses every run of line breaks / tabs into one space so that messages stay on one line.
std::string oneLine(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  bool in_break = false;
  for (char c : s) {
    if (c == '\n' || c == '\r' || c == '\t' || c == '\v' || c == '\f') {
      if (!in_break) out += ' ';
      in_break = true;
    } else {
      out += c;
      in_break = false;
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string sectionOf(const std::string& key) {
  const auto dot = key.find('.');
  return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

std::string nameOf(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::size_t levenshtein(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// ---------------------------------------------------------------------------------------------
// Schema look-ups and suggestions

std::vector<std::string> schemaSections(const Schema& schema) {
  std::vector<std::string> sections;
  for (const KeyDef& d : schema) {
    const std::string s = sectionOf(d.key);
    if (std::find(sections.begin(), sections.end(), s) == sections.end()) sections.push_back(s);
  }
  return sections;
}

bool isSection(const Schema& schema, const std::string& name) {
  const auto sections = schemaSections(schema);
  return std::find(sections.begin(), sections.end(), name) != sections.end();
}

// " (did you mean 'flow.mach'?)" or "". A key with the same name in another section wins (the
// section was mixed up); otherwise the nearest key by edit distance, if within 3 edits.
std::string keySuggestion(const Schema& schema, const std::string& key) {
  const std::string name = nameOf(key);
  const KeyDef* best = nullptr;
  std::size_t best_dist = std::numeric_limits<std::size_t>::max();
  for (const KeyDef& d : schema) {
    if (d.key != key && nameOf(d.key) == name) {
      const std::size_t dist = levenshtein(key, d.key);
      if (dist < best_dist) {
        best = &d;
        best_dist = dist;
      }
    }
  }
  if (!best) {
    for (const KeyDef& d : schema) {
      const std::size_t dist = levenshtein(key, d.key);
      if (dist < best_dist) {
        best = &d;
        best_dist = dist;
      }
    }
    if (best_dist > 3) best = nullptr;
  }
  return best ? fmt::format(" (did you mean '{}'?)", best->key) : std::string();
}

std::string sectionSuggestion(const Schema& schema, const std::string& section) {
  std::string best;
  std::size_t best_dist = std::numeric_limits<std::size_t>::max();
  for (const std::string& s : schemaSections(schema)) {
    const std::size_t dist = levenshtein(section, s);
    if (dist < best_dist) {
      best = s;
      best_dist = dist;
    }
  }
  if (best.empty() || best_dist > 3 || best_dist >= section.size()) return {};
  return fmt::format(" (did you mean [{}]?)", best);
}

std::size_t variantIndex(ValueType type) {
  switch (type) {
    case ValueType::Boolean:
      return 0;
    case ValueType::Integer:
      return 1;
    case ValueType::Real:
      return 2;
    case ValueType::String:
      return 3;
    case ValueType::RealList:
      return 4;
  }
  return 0;
}

const char* accessorFor(ValueType type) {
  switch (type) {
    case ValueType::Boolean:
      return "flag";
    case ValueType::Integer:
      return "integer";
    case ValueType::Real:
      return "real";
    case ValueType::String:
      return "text";
    case ValueType::RealList:
      return "reals";
  }
  return "?";
}

const KeyDef& requireKeyDef(const Schema& schema, const std::string& key, const char* caller) {
  const KeyDef* def = findKeyDef(schema, key);
  if (!def) {
    throw std::logic_error(
        oneLine(fmt::format("aeromol::io::Case::{}: unknown key '{}'{}", caller, key, keySuggestion(schema, key))));
  }
  return *def;
}

// ---------------------------------------------------------------------------------------------
// Validation

bool inRange(const KeyDef& def, double x) {
  const bool below_min = def.min && (def.min_exclusive ? x <= *def.min : x < *def.min);
  const bool above_max = def.max && (def.max_exclusive ? x >= *def.max : x > *def.max);
  return !below_min && !above_max;
}

// Checks a list of reals against the size limits of `def` and every element against its range.
// `element_text` is how the elements were written (file or override), used in messages when it
// has one entry per element; otherwise the elements are shown with formatValue.
std::string checkList(const KeyDef& def, const std::vector<double>& list,
                      const std::vector<std::string>& element_text) {
  if (list.size() < def.min_size) {
    return def.min_size == 1 ? std::string(": expected at least one real number")
                             : fmt::format(": expected at least {} real numbers", def.min_size);
  }
  if (def.max_size && list.size() > *def.max_size) {
    return fmt::format(": expected at most {} real number{} (got {})", *def.max_size, *def.max_size == 1 ? "" : "s",
                       list.size());
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const double x = list[i];
    const std::string shown = element_text.size() == list.size() ? element_text[i] : formatValue(Value(x));
    if (!std::isfinite(x)) return fmt::format(": element {} is not a finite real number", shown);
    if (!inRange(def, x)) return fmt::format(": element {} is out of range (expected {})", shown, rangeText(def));
  }
  return {};
}

// Checks a value of the right type against the constraints of `def`. Returns "" if it is
// acceptable, otherwise the tail of the message that follows "<source>: <key> = <value>".
// `element_text`: see checkList (lists only).
std::string checkValue(const KeyDef& def, const Value& v, const std::vector<std::string>& element_text = {}) {
  if (def.type == ValueType::RealList) return checkList(def, std::get<std::vector<double>>(v), element_text);
  double x = 0.0;
  bool numeric = false;
  if (def.type == ValueType::Real) {
    x = std::get<double>(v);
    if (!std::isfinite(x)) return ": expected a finite real number";
    numeric = true;
  } else if (def.type == ValueType::Integer) {
    x = static_cast<double>(std::get<std::int64_t>(v));
    numeric = true;
  }
  if (numeric && !inRange(def, x)) return fmt::format(" is out of range (expected {})", rangeText(def));
  if (def.type == ValueType::Integer && def.odd && std::get<std::int64_t>(v) % 2 == 0) {
    return ": expected an odd integer";
  }
  if (def.type == ValueType::String) {
    const std::string& s = std::get<std::string>(v);
    if (!def.choices.empty() && std::find(def.choices.begin(), def.choices.end(), s) == def.choices.end()) {
      std::string list;
      for (const auto& c : def.choices) list += (list.empty() ? "" : ", ") + c;
      return " is not one of: " + list;
    }
    if (!def.pattern.empty() && !matchesPattern(s, def.pattern)) {
      return fmt::format(" is not accepted (expected {})", def.pattern_hint.empty() ? def.pattern : def.pattern_hint);
    }
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// Values from TOML nodes and from override text

// How a TOML node is shown in messages. Arrays are shown as "[...]" unless `expand_array`, then
// with their elements (nested arrays and tables abbreviated).
std::string describeNode(const toml::node& node, bool expand_array = false) {
  if (auto b = node.as_boolean()) return formatValue(Value(b->get()));
  if (auto i = node.as_integer()) return formatValue(Value(i->get()));
  if (auto f = node.as_floating_point()) return formatValue(Value(f->get()));
  if (auto s = node.as_string()) return formatValue(Value(s->get()));
  if (auto a = node.as_array(); a && expand_array) {
    std::string out = "[";
    for (const toml::node& element : *a) out += (out.size() > 1 ? ", " : "") + describeNode(element);
    return out + "]";
  }
  if (node.is_array()) return "[...]";
  if (node.is_table()) return "{...}";
  std::ostringstream os;
  if (auto d = node.as_date())
    os << d->get();
  else if (auto t = node.as_time())
    os << t->get();
  else if (auto dt = node.as_date_time())
    os << dt->get();
  return os.str();
}

// Converts a TOML node to the schema type of `def`. Returns "" on success, otherwise the tail of
// the message ("expected ..."). For lists, `element_text` receives how each element was written.
std::string valueFromNode(const KeyDef& def, const toml::node& node, Value& out,
                          std::vector<std::string>& element_text) {
  switch (def.type) {
    case ValueType::Boolean:
      if (auto b = node.as_boolean()) {
        out = b->get();
        return {};
      }
      return ": expected a boolean (true or false)";
    case ValueType::Integer:
      if (auto i = node.as_integer()) {
        out = i->get();
        return {};
      }
      return ": expected an integer";
    case ValueType::Real:
      if (auto f = node.as_floating_point()) {
        out = f->get();
        return {};
      }
      if (auto i = node.as_integer()) {
        out = static_cast<double>(i->get());
        return {};
      }
      return ": expected a real number";
    case ValueType::String:
      if (auto s = node.as_string()) {
        out = s->get();
        return {};
      }
      return ": expected a quoted string";
    case ValueType::RealList: {
      const toml::array* array = node.as_array();
      if (!array) return ": expected a list of real numbers";
      std::vector<double> list;
      list.reserve(array->size());
      element_text.clear();
      for (const toml::node& element : *array) {
        if (auto f = element.as_floating_point())
          list.push_back(f->get());
        else if (auto i = element.as_integer())
          list.push_back(static_cast<double>(i->get()));
        else
          return ": expected a list of real numbers";
        element_text.push_back(describeNode(element));
      }
      out = std::move(list);
      return {};
    }
  }
  return ": unsupported type";
}

// Parses a real number written on the command line (a leading '+' is allowed); non-finite
// values are returned as parsed and rejected by checkValue.
bool parseReal(const std::string& text, double& out) {
  std::string number = text;
  if (!number.empty() && number[0] == '+') number.erase(0, 1);
  if (number.empty() || number[0] == '+') return false;
  const auto [ptr, ec] = std::from_chars(number.data(), number.data() + number.size(), out);
  if (ec == std::errc::result_out_of_range) {
    // Overflow gives +-inf (rejected later as not finite), underflow a tiny value or 0.
    out = std::strtod(number.c_str(), nullptr);
    return ptr == number.data() + number.size();
  }
  return ec == std::errc() && ptr == number.data() + number.size();
}

// Parses override text according to the schema type of `def`; same convention as valueFromNode.
// A list is written as comma-separated numbers, optionally in brackets: 0,0.25 or [0, 0.25].
std::string valueFromText(const KeyDef& def, const std::string& text, Value& out,
                          std::vector<std::string>& element_text) {
  switch (def.type) {
    case ValueType::Boolean: {
      const std::string t = lower(text);
      if (t == "true" || t == "1" || t == "yes") {
        out = true;
        return {};
      }
      if (t == "false" || t == "0" || t == "no") {
        out = false;
        return {};
      }
      return ": expected a boolean (true/false, yes/no or 1/0)";
    }
    case ValueType::Integer: {
      std::string digits = text;
      if (!digits.empty() && digits[0] == '+') digits.erase(0, 1);
      const bool all_digits = !digits.empty() &&
                              std::all_of(digits.begin() + (digits[0] == '-' ? 1 : 0), digits.end(),
                                          [](char c) { return c >= '0' && c <= '9'; }) &&
                              digits != "-";
      if (!all_digits) return ": expected an integer";
      std::int64_t value = 0;
      const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
      if (ec == std::errc::result_out_of_range) return ": expected an integer (value too large)";
      if (ec != std::errc() || ptr != digits.data() + digits.size()) return ": expected an integer";
      out = value;
      return {};
    }
    case ValueType::Real: {
      double value = 0.0;
      if (!parseReal(text, value)) return ": expected a real number";
      out = value;
      return {};
    }
    case ValueType::RealList: {
      std::string body = text;
      const bool open = !body.empty() && body.front() == '[';
      const bool close = !body.empty() && body.back() == ']';
      if (open != close || (open && body.size() < 2)) return ": expected a list of real numbers (unbalanced brackets)";
      if (open) body = trim(body.substr(1, body.size() - 2));
      std::vector<double> list;
      element_text.clear();
      if (!body.empty()) {
        std::size_t begin = 0;
        while (true) {
          const std::size_t comma = std::min(body.find(',', begin), body.size());
          const std::string item = trim(body.substr(begin, comma - begin));
          double value = 0.0;
          if (item.empty()) return ": expected a list of real numbers separated by commas (empty element)";
          if (!parseReal(item, value))
            return fmt::format(": expected a list of real numbers ('{}' is not a number)", item);
          list.push_back(value);
          element_text.push_back(item);
          if (comma == body.size()) break;
          begin = comma + 1;
        }
      }
      out = std::move(list);
      return {};
    }
    case ValueType::String: {
      std::string s = text;
      if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front()) {
        s = s.substr(1, s.size() - 2);
      }
      out = std::move(s);
      return {};
    }
  }
  return ": unsupported type";
}

nlohmann::json toJsonValue(const Value& v) {
  struct Visitor {
    nlohmann::json operator()(bool b) const { return nlohmann::json(b); }
    nlohmann::json operator()(std::int64_t i) const { return nlohmann::json(i); }
    nlohmann::json operator()(double d) const { return nlohmann::json(d); }
    nlohmann::json operator()(const std::string& s) const { return nlohmann::json(s); }
    nlohmann::json operator()(const std::vector<double>& list) const {
      nlohmann::json array = nlohmann::json::array();
      for (const double x : list) array.push_back(x);
      return array;
    }
  };
  return std::visit(Visitor{}, v);
}

}  // namespace

// -----------------------------------------------------------------------------------------------

CaseError::CaseError(const std::string& message) : std::runtime_error(oneLine(message)) {}

Case::Case(const Schema& schema, std::string source, std::string base_dir)
    : schema_(&schema), source_(std::move(source)), base_dir_(std::move(base_dir)) {
  for (const KeyDef& d : schema) values_[d.key] = Entry{d.default_value, Origin::Default};
}

Case Case::fromFile(const Schema& schema, const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path, ec)) {
    throw CaseError(fmt::format("{}: cannot open case file", path));
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw CaseError(fmt::format("{}: cannot read case file", path));

  Case c(schema, path, std::filesystem::path(path).parent_path().string());
  c.loadToml(buffer.str());
  for (const std::string& o : overrides) c.applyOverride(o);
  c.validateCrossKeys();
  return c;
}

Case Case::fromString(const Schema& schema, const std::string& toml_text, const std::string& source_name,
                      const std::vector<std::string>& overrides) {
  Case c(schema, source_name, "");
  c.loadToml(toml_text);
  for (const std::string& o : overrides) c.applyOverride(o);
  c.validateCrossKeys();
  return c;
}

void Case::loadToml(const std::string& toml_text) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_);
  } catch (const toml::parse_error& e) {
    throw CaseError(fmt::format("{}: parse error at line {}, column {}: {}", source_, e.source().begin.line,
                                e.source().begin.column, e.description()));
  }

  // Collect every problem with its position and report the first one in file order (tables
  // iterate in key order, not file order).
  using Problem = std::tuple<toml::source_index, toml::source_index, std::string>;
  std::vector<Problem> problems;
  auto report = [&](const toml::source_region& where, std::string message) {
    problems.emplace_back(where.begin.line, where.begin.column, std::move(message));
  };
  auto whereOf = [](const toml::key& k, const toml::node& n) -> const toml::source_region& {
    return k.source().begin.line > 0 ? k.source() : n.source();
  };

  for (auto&& [section_key, section_node] : root) {
    const std::string section(section_key.str());
    const toml::source_region& where = whereOf(section_key, section_node);
    if (!section_node.is_table()) {
      if (isSection(*schema_, section)) {
        if (section_node.is_array_of_tables()) {
          report(where,
                 fmt::format("{}: [[{}]] is not allowed (write a single [{}] section)", source_, section, section));
        } else {
          report(where, fmt::format("{}: '{}' must be a section [{}], not a value", source_, section, section));
        }
      } else {
        report(where, fmt::format("{}: key '{}' must be inside a section{}", source_, section,
                                  keySuggestion(*schema_, section)));
      }
      continue;
    }
    if (!isSection(*schema_, section)) {
      report(where, fmt::format("{}: unknown section [{}]{}", source_, section, sectionSuggestion(*schema_, section)));
      continue;
    }
    for (auto&& [name_key, node] : *section_node.as_table()) {
      const std::string key = section + "." + std::string(name_key.str());
      const toml::source_region& at = whereOf(name_key, node);
      if (node.is_table()) {
        report(at, fmt::format("{}: nested table [{}] is not allowed (sections hold only name = value pairs)", source_,
                               key));
        continue;
      }
      const KeyDef* def = findKeyDef(*schema_, key);
      if (!def) {
        report(at, fmt::format("{}: unknown key '{}'{}", source_, key, keySuggestion(*schema_, key)));
        continue;
      }
      Value v;
      std::vector<std::string> element_text;
      std::string problem = valueFromNode(*def, node, v, element_text);
      if (problem.empty()) problem = checkValue(*def, v, element_text);
      if (!problem.empty()) {
        report(at, fmt::format("{}: {} = {}{}", source_, key, describeNode(node, def->type == ValueType::RealList),
                               problem));
        continue;
      }
      values_[key] = Entry{std::move(v), Origin::File};
    }
  }

  if (!problems.empty()) {
    const auto first = std::min_element(problems.begin(), problems.end(), [](const Problem& a, const Problem& b) {
      return std::tie(std::get<0>(a), std::get<1>(a)) < std::tie(std::get<0>(b), std::get<1>(b));
    });
    throw CaseError(std::get<2>(*first));
  }
}

void Case::applyOverride(const std::string& assignment) {
  const std::string subject = "--set " + assignment;
  const auto eq = assignment.find('=');
  const std::string key = eq == std::string::npos ? std::string() : trim(assignment.substr(0, eq));
  if (key.empty()) throw CaseError(subject + ": expected key=value");

  const KeyDef* def = findKeyDef(*schema_, key);
  if (!def) throw CaseError(fmt::format("{}: unknown key '{}'{}", subject, key, keySuggestion(*schema_, key)));

  Value v;
  std::vector<std::string> element_text;
  std::string problem = valueFromText(*def, trim(assignment.substr(eq + 1)), v, element_text);
  if (problem.empty()) problem = checkValue(*def, v, element_text);
  if (!problem.empty()) throw CaseError(subject + problem);
  values_[key] = Entry{std::move(v), Origin::Override};
}

std::string Case::describeOrigin(const std::string& key) const {
  switch (values_.at(key).origin) {
    case Origin::Default:
      return " (default)";
    case Origin::File:
      return "";
    case Origin::Override:
      return " (from --set)";
    case Origin::Program:
      return " (set in code)";
  }
  return "";
}

void Case::validateCrossKeys() const {
  if (schema_->cross_key_rules) schema_->cross_key_rules(*this);
}

const Case::Entry& Case::entry(const std::string& key, ValueType wanted, const char* accessor) const {
  const KeyDef& def = requireKeyDef(*schema_, key, accessor);
  if (def.type != wanted) {
    throw std::logic_error(fmt::format("aeromol::io::Case::{}: key '{}' is a {}, read it with Case::{}", accessor, key,
                                       typeName(def.type), accessorFor(def.type)));
  }
  return values_.at(key);
}

bool Case::flag(const std::string& key) const { return std::get<bool>(entry(key, ValueType::Boolean, "flag").value); }

std::int64_t Case::integer(const std::string& key) const {
  return std::get<std::int64_t>(entry(key, ValueType::Integer, "integer").value);
}

double Case::real(const std::string& key) const { return std::get<double>(entry(key, ValueType::Real, "real").value); }

const std::string& Case::text(const std::string& key) const {
  return std::get<std::string>(entry(key, ValueType::String, "text").value);
}

const std::vector<double>& Case::reals(const std::string& key) const {
  return std::get<std::vector<double>>(entry(key, ValueType::RealList, "reals").value);
}

bool Case::isSet(const std::string& key) const {
  requireKeyDef(*schema_, key, "isSet");
  return values_.at(key).origin != Origin::Default;
}

void Case::set(const std::string& key, Value v) {
  const KeyDef& def = requireKeyDef(*schema_, key, "set");
  if (def.type == ValueType::Real && std::holds_alternative<std::int64_t>(v)) {
    v = static_cast<double>(std::get<std::int64_t>(v));
  }
  if (v.index() != variantIndex(def.type)) {
    static const char* const held[] = {"boolean", "integer", "real", "string", "list of reals"};
    static_assert(std::size(held) == std::variant_size_v<Value>);
    throw std::logic_error(
        fmt::format("aeromol::io::Case::set: key '{}' is a {}, not a {}", key, typeName(def.type), held[v.index()]));
  }
  const std::string problem = checkValue(def, v);
  if (!problem.empty()) throw CaseError(fmt::format("Case::set: {} = {}{}", key, formatValue(v), problem));

  Entry& slot = values_.at(key);
  const Entry previous = slot;
  slot = Entry{std::move(v), Origin::Program};
  try {
    validateCrossKeys();
  } catch (...) {
    slot = previous;
    throw;
  }
}

std::string Case::resolvePathValue(const std::string& key, const std::string& value) const {
  if (value.empty()) return value;
  const std::filesystem::path p(value);
  // A path typed on the command line means what the shell around it means: the working directory.
  if (p.is_absolute() || base_dir_.empty() || values_.at(key).origin == Origin::Override) return value;
  return (std::filesystem::path(base_dir_) / p).lexically_normal().string();
}

std::string Case::resolvePath(const std::string& key) const { return resolvePathValue(key, text(key)); }

std::vector<std::string> Case::resolvePathList(const std::string& key) const {
  std::vector<std::string> out;
  std::stringstream list(text(key));
  for (std::string item; std::getline(list, item, ',');) {
    const auto first = item.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    out.push_back(resolvePathValue(key, item.substr(first, item.find_last_not_of(" \t") - first + 1)));
  }
  return out;
}

nlohmann::json Case::toJson() const {
  nlohmann::json j = nlohmann::json::object();
  for (const KeyDef& d : *schema_) {
    j[sectionOf(d.key)][nameOf(d.key)] = toJsonValue(values_.at(d.key).value);
  }
  return j;
}

std::string Case::toToml() const {
  std::string out = fmt::format("# aeromol case: effective values of {}, defaults included\n", oneLine(source_));
  std::string section;
  for (const KeyDef& d : *schema_) {
    const std::string s = sectionOf(d.key);
    if (s != section) {
      section = s;
      out += fmt::format("\n[{}]\n", s);
    }
    out += fmt::format("# {}\n{} = {}\n", oneLine(d.description), nameOf(d.key), formatValue(values_.at(d.key).value));
  }
  return out;
}

}  // namespace aeromol::io
