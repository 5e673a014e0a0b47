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
// size), all listed in caseSchema(). A list of reals is a TOML array of numbers
// (`reduced_frequencies = [0, 0.125, 0.5]`). Values may also be overridden from the command line with strings
// "key=value" (`--set flow.mach=0.5`; lists as `--set motion.reduced_frequencies=0,0.25,0.5`
// or `[0, 0.25, 0.5]`). Mistakes in the file or in an override raise CaseError
// with a one-line message naming the source, the key and what was expected; mistakes in C++
// code that uses a Case (unknown key, wrong accessor type) raise std::logic_error.
#include <cstddef>
#include <cstdint>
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
  std::optional<double> min, max;  // numeric range (for lists: of every element); inclusive
  bool min_exclusive = false, max_exclusive = false;  // unless *_exclusive
  std::vector<std::string> choices;  // for strings, empty = any
  std::string description;           // one sentence, used in docs and in toToml() comments
  bool odd = false;                  // integers: value must be odd
  std::string pattern;               // strings: accepted forms separated by '|', '#' = any digit
                                     // (e.g. "naca####|naca64a010"); empty = any
  std::string pattern_hint;          // strings: human-readable form of `pattern` for messages and docs
  std::size_t min_size = 0;          // lists: fewest elements (0 allows an empty list)
  std::optional<std::size_t> max_size;  // lists: most elements; unset = no limit
};

// The schema, in documentation order (sections appear in the order of their first key).
const std::vector<KeyDef>& caseSchema();

// The definition of `key` ("section.name"), or nullptr if the schema has no such key.
const KeyDef* findKeyDef(const std::string& key);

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
std::string caseReferenceMarkdown();

// A mistake in a case file or an override. The message is always a single line.
class CaseError : public std::runtime_error {
public:
  explicit CaseError(const std::string& message);
};

class Case {
public:
  // Reads and validates a case file, then applies `overrides` ("key=value" strings) in order.
  // Errors from the file use `path` as given as their source; errors from overrides use
  // "--set key=value". Relative paths in the case (see resolvePath) are relative to the
  // directory of `path`.
  static Case fromFile(const std::string& path, const std::vector<std::string>& overrides = {});
  // As fromFile, but from text in memory; `source_name` is used in messages. Relative paths in
  // the case stay relative to the current working directory.
  static Case fromString(const std::string& toml_text, const std::string& source_name,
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

  // Rules that involve more than one key (mesh.airfoil_points < mesh.ni). Called at
  // construction and by set(); throws CaseError naming both keys.
  void validateCrossKeys() const;

  // The string value of `key` as a file path: empty stays empty, absolute stays as is, relative
  // is taken relative to the directory of the case file (when read with fromFile).
  std::string resolvePath(const std::string& key) const;

  // The effective case, every key including defaults: {"section": {"name": value}}. Integers are
  // JSON integers, reals JSON reals, lists of reals JSON arrays of reals.
  nlohmann::json toJson() const;
  // The effective case as a TOML case file (with the descriptions as comments); reading it back
  // gives the same values.
  std::string toToml() const;

  // The name errors from the file were reported under (the path given to fromFile, or the
  // source_name given to fromString).
  const std::string& source() const { return source_; }

private:
  enum class Origin { Default, File, Override, Program };
  struct Entry {
    Value value;
    Origin origin = Origin::Default;
  };

  Case(std::string source, std::string base_dir);
  void loadToml(const std::string& toml_text);
  void applyOverride(const std::string& assignment);
  const Entry& entry(const std::string& key, ValueType wanted, const char* accessor) const;
  std::string describeOrigin(const std::string& key) const;

  std::string source_;
  std::string base_dir_;
  std::map<std::string, Entry> values_;
};

}  // namespace aeromol::io
