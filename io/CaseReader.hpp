#pragma once
/// \file
/// \brief Case-file reading: a thin layer over yaml-cpp whose every error names the file, the
/// 1-based line and the dotted key, `FILE:LINE: key 'a.b.c': message`.
///
/// A CaseNode is a YAML node plus where it came from (file, key path, line). Typed getters come
/// in three forms: `number(key)` (required: a missing key is an error at the parent's line),
/// `number_or(key, fallback)` (the fallback when the key is absent) and `optional_number(key)`.
/// A key that is present must hold a value of the right type: an empty value (`key:`) is an
/// error, not an absent key. Duplicate keys in a map are always an error. Quantities are parsed
/// by core/Units.hpp ("5.5 mm"); their bounds (Bound) are checked on the SI value.

#include <yaml-cpp/yaml.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/Units.hpp"

namespace oredem::io {

/// \brief The one error type of case and materials files: `FILE:LINE: key 'a.b': message`.
class CaseError : public std::runtime_error {
 public:
  /// \p line is 1-based (0: unknown, left out of what()); \p key is empty when none applies.
  CaseError(std::string file, int line, std::string key, std::string message);

  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }            ///< 1-based; 0 when unknown
  const std::string& key() const noexcept { return key_; }  ///< dotted key path, may be empty
  const std::string& message() const noexcept { return message_; }  ///< without the location

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string message_;
};

/// \brief Words and the enumerators they stand for, for CaseNode::as_enum.
template <class E>
using Choices = std::vector<std::pair<std::string, E>>;

/// \brief A YAML node of a case file with its file name, key path and line.
class CaseNode {
 public:
  /// \brief Wraps \p node; \p line is 1-based (the line of the node's key when it has one).
  CaseNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string key, int line);

  const YAML::Node& yaml() const { return node_; }
  const std::string& file() const { return *file_; }
  const std::string& key() const { return key_; }  ///< "materials.copper_ore.density", "pairs[0]"
  int line() const { return line_; }               ///< 1-based

  bool is_null() const { return node_.IsNull(); }
  bool is_scalar() const { return node_.IsScalar(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_map() const { return node_.IsMap(); }
  /// \brief "a map", "a sequence", "the value 'abc'", "an empty value", for messages.
  std::string describe() const;

  /// \brief The error at this node, `FILE:LINE: key 'KEY': message`.
  CaseError error(const std::string& message) const;
  /// \brief Throws error(message).
  [[noreturn]] void fail(const std::string& message) const;
  /// \brief Throws error(message) unless \p condition holds.
  void require(bool condition, const std::string& message) const {
    if (!condition) fail(message);
  }

  // ---- structure ----
  /// \brief Throws unless this is a map; returns *this.
  const CaseNode& expect_map() const;
  /// \brief Throws unless this is a sequence (of \p size elements when \p size > 0); returns *this.
  const CaseNode& expect_sequence(std::size_t size = 0) const;
  /// \brief Whether this map has \p key (false when this is not a map).
  bool has(const std::string& key) const;
  /// \brief The value of a required key of this map.
  CaseNode child(const std::string& key) const;
  /// \brief The value of a key of this map, if present.
  std::optional<CaseNode> optional_child(const std::string& key) const;
  /// \brief child(key), which must be a map.
  CaseNode map(const std::string& key) const { return child(key).expect_map(); }
  /// \brief The elements of child(key), which must be a sequence.
  std::vector<CaseNode> sequence(const std::string& key) const { return child(key).elements(); }
  /// \brief The elements of this sequence, keyed "KEY[i]".
  std::vector<CaseNode> elements() const;
  /// \brief The keys and values of this map in file order.
  std::vector<std::pair<std::string, CaseNode>> entries() const;
  /// \brief Throws at the first key of this map not in \p allowed (naming its line and the
  /// closest allowed key) or the first duplicate key.
  void check_keys(const std::vector<std::string>& allowed) const;

  // ---- this node's value ----
  double as_number(Bound bound = Bound::any) const;
  /// \brief An integer written as one ("3"; "2.5" and "3.0" are refused).
  long long as_integer(Bound bound = Bound::any) const;
  std::string as_string() const;
  /// \brief true/false (yes/no, on/off, as YAML reads them).
  bool as_bool() const;
  /// \brief A quantity in SI units (see core/Units.hpp; \p default_unit for a bare number).
  double as_quantity(Quantity q, Bound bound = Bound::any, std::string_view default_unit = {}) const;
  /// \brief One of the \p allowed words (the message lists them).
  std::string as_enum(const std::vector<std::string>& allowed) const;
  template <class E>
  E as_enum(const Choices<E>& choices) const;
  /// \brief A sequence of numbers (of \p size elements when \p size > 0).
  std::vector<double> as_numbers(std::size_t size = 0, Bound bound = Bound::any) const;

  // ---- values of keys of this map: required, with a fallback, optional ----
  double quantity(const std::string& key, Quantity q, Bound bound = Bound::any,
                  std::string_view default_unit = {}) const;
  double quantity_or(const std::string& key, Quantity q, double fallback, Bound bound = Bound::any,
                     std::string_view default_unit = {}) const;
  std::optional<double> optional_quantity(const std::string& key, Quantity q, Bound bound = Bound::any,
                                          std::string_view default_unit = {}) const;
  double number(const std::string& key, Bound bound = Bound::any) const;
  double number_or(const std::string& key, double fallback, Bound bound = Bound::any) const;
  std::optional<double> optional_number(const std::string& key, Bound bound = Bound::any) const;
  long long integer(const std::string& key, Bound bound = Bound::any) const;
  long long integer_or(const std::string& key, long long fallback, Bound bound = Bound::any) const;
  std::string string(const std::string& key) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  bool boolean(const std::string& key) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string enumeration(const std::string& key, const std::vector<std::string>& allowed) const;
  std::string enumeration_or(const std::string& key, const std::vector<std::string>& allowed,
                             const std::string& fallback) const;
  template <class E>
  E enumeration(const std::string& key, const Choices<E>& choices) const {
    return child(key).as_enum(choices);
  }
  template <class E>
  E enumeration_or(const std::string& key, const Choices<E>& choices, E fallback) const {
    const auto c = optional_child(key);
    return c ? c->as_enum(choices) : fallback;
  }

 private:
  std::string scalar(const char* expected) const;  // the scalar text, or fail "expected ..., got ..."
  void check_bound(double value, Bound bound, const std::string& shown) const;
  std::string child_key(const std::string& key) const;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string key_;
  int line_;
};

/// \brief " (did you mean 'x'?)" for the word of \p allowed closest to \p word (ignoring case),
/// or "" when none is close; for messages about unknown keys and names.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& allowed);

/// \brief A parsed YAML case or materials file; syntax errors are CaseErrors with their line.
class CaseReader {
 public:
  /// \brief Reads and parses the file at \p path (errors name \p path).
  static CaseReader from_file(const std::string& path);
  /// \brief Parses \p text; errors name \p file_name.
  static CaseReader from_string(const std::string& text, const std::string& file_name = "<string>");

  const std::string& file() const { return *file_; }
  /// \brief The document's top node (key path empty).
  CaseNode root() const;

 private:
  CaseReader(YAML::Node root, std::shared_ptr<const std::string> file) : root_(std::move(root)), file_(std::move(file)) {}
  YAML::Node root_;
  std::shared_ptr<const std::string> file_;
};

template <class E>
E CaseNode::as_enum(const Choices<E>& choices) const {
  std::vector<std::string> words;
  words.reserve(choices.size());
  for (const auto& c : choices) words.push_back(c.first);
  const std::string word = as_enum(words);
  for (const auto& c : choices)
    if (c.first == word) return c.second;
  fail("internal error: no enumerator for '" + word + "'");
}

}  // namespace oredem::io
