#pragma once
// Case files: the TOML input that describes one run, checked against a fixed schema.
//
// A case file holds one table per section and plain `name = value` pairs inside each:
//
//   [flow]
//   mach = 0.8
//   alpha_deg = 1.25
//
// Every key has a type, a default and optional constraints (range, choices, pattern, odd, list
// size), all listed in the schema the case is read with. A list of reals is a TOML array of numbers
// (`reduced_frequencies = [0, 0.125, 0.5]`). Values may also be overridden from the command line with strings
// "key=value" (`--set flow.mach=0.5`; lists as `--set motion.reduced_frequencies=0,0.25,0.5`
// or `[0, 0.25, 0.5]`). Mistakes in the file or in an override raise CaseError
// with a one-line message naming the source, the key and what was expected; mistakes in C++
// code that uses a Case (unknown key, wrong accessor type) raise std::logic_error.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace aeromol::io {

// The alternatives of Value are in the order of ValueType: Value::index() == ValueType.
enum class ValueType { Boolean, Integer, Real, String, RealList };

using Value = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

struct KeyDef {
  std::string key;  // "section.name"
  ValueType type;
  Value default_value;
  std::optional<double> min, max;                     // numeric range (for lists: of every element); inclusive
  bool min_exclusive = false, max_exclusive = false;  // unless *_exclusive
  std::vector<std::string> choices;                   // for strings, empty = any
  std::string description;                            // one sentence, used in docs and in toToml() comments
  bool odd = false;                                   // integers: value must be odd
  std::string pattern;                                // strings: accepted forms separated by '|', '#' = any digit
                                                      // (e.g. "naca####|naca64a010"); empty = any
  std::string pattern_hint;                           // strings: human-readable form of `pattern` for messages and docs
  std::size_t min_size = 0;                           // lists: fewest elements (0 allows an empty list)
  std::optional<std::size_t> max_size;                // lists: most elements; unset = no limit
};

class Case;

// A schema: every key in documentation order (sections appear in the order of their first key),
// and the rules between keys, which throw CaseError naming the keys (checked when a case is read
// and after every set()). aeromol's is analysis::caseSchema() (analysis/CaseKeys.hpp).
struct Schema : std::vector<KeyDef> {
  std::function<void(const Case&)> cross_key_rules;
};

// Builder so that a schema table reads one key per statement.
class Def {
public:
  Def(std::string key, ValueType type, Value default_value, std::string description) {
    d_.key = std::move(key);
    d_.type = type;
    d_.default_value = std::move(default_value);
    d_.description = std::move(description);
  }
  Def& atLeast(double v) {
    d_.min = v;
    d_.min_exclusive = false;
    return *this;
  }
  Def& above(double v) {
    d_.min = v;
    d_.min_exclusive = true;
    return *this;
  }
  Def& atMost(double v) {
    d_.max = v;
    d_.max_exclusive = false;
    return *this;
  }
  Def& below(double v) {
    d_.max = v;
    d_.max_exclusive = true;
    return *this;
  }
  Def& oneOf(std::vector<std::string> choices) {
    d_.choices = std::move(choices);
    return *this;
  }
  Def& odd() {
    d_.odd = true;
    return *this;
  }
  Def& sizeBetween(std::size_t min_size, std::size_t max_size) {
    d_.min_size = min_size;
    d_.max_size = max_size;
    return *this;
  }
  Def& matching(std::string forms, std::string hint) {
    d_.pattern = std::move(forms);
    d_.pattern_hint = std::move(hint);
    return *this;
  }
  operator KeyDef() const { return d_; }

private:
  KeyDef d_;
};

constexpr ValueType kBool = ValueType::Boolean;
constexpr ValueType kInt = ValueType::Integer;
constexpr ValueType kReal = ValueType::Real;
constexpr ValueType kText = ValueType::String;
constexpr ValueType kList = ValueType::RealList;

// The definition of `key` ("section.name"), or nullptr if the schema has no such key.
const KeyDef* findKeyDef(const Schema& schema, const std::string& key);

// True if `value` matches one of the forms of a KeyDef::pattern (see there); an empty pattern
// matches everything.
bool matchesPattern(const std::string& value, const std::string& pattern);

// "boolean", "integer", "real", "string" or "list of reals".
std::string typeName(ValueType type);

// A value written as a TOML literal: true, 159, 0.8, 15.0, "van-leer", [0.0, 0.5] (strings quoted
// and escaped; reals, also in lists, always carry a decimal point or an exponent).
std::string formatValue(const Value& v);

// The numeric range of `def` as text, e.g. "> 0", ">= -30 and <= 30"; empty if unbounded. For
// lists it is the range of each element (without the word "each").
std::string rangeText(const KeyDef& def);

// The schema rendered as Markdown (one table per section: key, type, default, allowed, meaning);
// the source of docs/case-reference.md.
std::string caseReferenceMarkdown(const Schema& schema);

// A mistake in a case file or an override. The message is always a single line.
class CaseError : public std::runtime_error {
public:
  explicit CaseError(const std::string& message);
};

class Case {
public:
  // Reads and validates a case file, then applies `overrides` ("key=value" strings) in order.
  // Errors from the file use `path` as given as their source; errors from overrides use
  // "--set key=value". Relative paths in the case file (see resolvePath) are relative to the
  // directory of `path`, those of overrides to the working directory.
  static Case fromFile(const Schema& schema, const std::string& path, const std::vector<std::string>& overrides = {});
  // As fromFile, but from text in memory; `source_name` is used in messages. Relative paths in
  // the case stay relative to the current working directory.
  static Case fromString(const Schema& schema, const std::string& toml_text, const std::string& source_name,
                         const std::vector<std::string>& overrides = {});

  // Typed accessors; an unknown key or an accessor that does not match the key's schema type
  // throws std::logic_error.
  bool flag(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  double real(const std::string& key) const;
  const std::string& text(const std::string& key) const;
  const std::vector<double>& reals(const std::string& key) const;

  // True if the key was given in the file, by an override or by set(); false if it holds its
  // default.
  bool isSet(const std::string& key) const;

  // Programmatic change of one value. The value must have the key's schema type (an integer is
  // accepted for a real key) or std::logic_error is thrown. The value is validated like one from
  // a file, and so are the cross-key rules afterwards; on failure CaseError is thrown and the
  // case is left unchanged. Because of the cross-key rules the order of several set() calls can
  // matter (e.g. lower mesh.airfoil_points before lowering mesh.ni).
  void set(const std::string& key, Value v);

  // The schema's rules that involve more than one key (e.g. mesh.airfoil_points < mesh.ni).
  // Called at construction and by set(); throws CaseError naming the keys.
  void validateCrossKeys() const;
  // " (default)", " (from --set)", " (set in code)" or "" (from the file): where the value came from.
  std::string describeOrigin(const std::string& key) const;

  // The string value of `key` as a file path: empty stays empty, absolute stays as is, relative
  // is taken relative to the directory of the case file (when read with fromFile) if the case file
  // gave it, relative to the working directory if an override (--set) did.
  std::string resolvePath(const std::string& key) const;
  // The same for a comma-separated list of paths (spaces around each trimmed; empty: none).
  std::vector<std::string> resolvePathList(const std::string& key) const;

  // The effective case, every key including defaults: {"section": {"name": value}}. Integers are
  // JSON integers, reals JSON reals, lists of reals JSON arrays of reals.
  nlohmann::json toJson() const;
  // The effective case as a TOML case file (with the descriptions as comments); reading it back
  // gives the same values.
  std::string toToml() const;

  // The name errors from the file were reported under (the path given to fromFile, or the
  // source_name given to fromString).
  const std::string& source() const { return source_; }
  const Schema& schema() const { return *schema_; }

private:
  enum class Origin { Default, File, Override, Program };
  struct Entry {
    Value value;
    Origin origin = Origin::Default;
  };

  Case(const Schema& schema, std::string source, std::string base_dir);
  void loadToml(const std::string& toml_text);
  void applyOverride(const std::string& assignment);
  const Entry& entry(const std::string& key, ValueType wanted, const char* accessor) const;

  const Schema* schema_;
  std::string source_;
  std::string base_dir_;
  // `value` (one path of `key`) resolved as resolvePath describes.
  std::string resolvePathValue(const std::string& key, const std::string& value) const;
  std::map<std::string, Entry> values_;
};

}  // namespace aeromol::io
