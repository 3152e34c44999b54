#include "io/CaseReader.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace oredem::io {
namespace {

std::string location(const std::string& file, int line, const std::string& key, const std::string& message) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": ";
  if (!key.empty()) out += "key '" + key + "': ";
  return out + message;
}

int line_of(const YAML::Mark& mark, int fallback) { return mark.is_null() ? fallback : mark.line + 1; }

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string did_you_mean(const std::string& word, const std::vector<std::string>& allowed) {
  const std::string w = lower(word);
  std::size_t best = std::string::npos;
  const std::string* best_word = nullptr;
  for (const auto& a : allowed) {
    const std::size_t d = edit_distance(w, lower(a));
    if (d < best) best = d, best_word = &a;
  }
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  if (!best_word || best > limit) return {};
  return " (did you mean '" + *best_word + "'?)";
}

namespace {

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

bool parse_double(const std::string& text, double& value) {
  std::string s = trim(text);
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  if (s.empty()) return false;
  const char c0 = s[0] == '-' && s.size() > 1 ? s[1] : s[0];
  if (!(std::isdigit(static_cast<unsigned char>(c0)) || c0 == '.')) return false;  // no inf, nan
  const auto r = std::from_chars(s.data(), s.data() + s.size(), value);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(value);
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

// ---- CaseError ----

CaseError::CaseError(std::string file, int line, std::string key, std::string message)
    : std::runtime_error(location(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      message_(std::move(message)) {}

// ---- CaseNode: structure ----

CaseNode::CaseNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string key, int line)
    : node_(std::move(node)), file_(std::move(file)), key_(std::move(key)), line_(line) {}

std::string CaseNode::describe() const {
  switch (node_.Type()) {
    case YAML::NodeType::Null: return "an empty value";
    case YAML::NodeType::Scalar: return "the value " + quoted(node_.Scalar());
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

CaseError CaseNode::error(const std::string& message) const { return CaseError(*file_, line_, key_, message); }

void CaseNode::fail(const std::string& message) const { throw error(message); }

std::string CaseNode::child_key(const std::string& key) const { return key_.empty() ? key : key_ + "." + key; }

const CaseNode& CaseNode::expect_map() const {
  if (!node_.IsMap()) fail("expected a map of keys, got " + describe());
  return *this;
}

const CaseNode& CaseNode::expect_sequence(std::size_t size) const {
  if (!node_.IsSequence()) fail("expected a sequence, got " + describe());
  if (size > 0 && node_.size() != size)
    fail("expected a sequence of " + std::to_string(size) + " values, got " + std::to_string(node_.size()));
  return *this;
}

std::vector<std::pair<std::string, CaseNode>> CaseNode::entries() const {
  expect_map();
  std::vector<std::pair<std::string, CaseNode>> out;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const int key_line = line_of(it->first.Mark(), line_);
    if (!it->first.IsScalar())
      throw CaseError(*file_, key_line, key_, "map keys must be plain words, got a " +
                                                  std::string(it->first.IsMap() ? "map" : "sequence or empty key"));
    const std::string k = it->first.Scalar();
    for (const auto& [seen, node] : out)
      if (seen == k)
        throw CaseError(*file_, key_line, child_key(k), "duplicate key (first at line " + std::to_string(node.line()) + ")");
    out.emplace_back(k, CaseNode(it->second, file_, child_key(k), key_line));
  }
  return out;
}

bool CaseNode::has(const std::string& key) const { return node_.IsMap() && optional_child(key).has_value(); }

std::optional<CaseNode> CaseNode::optional_child(const std::string& key) const {
  for (auto& [k, node] : entries())
    if (k == key) return node;
  return std::nullopt;
}

CaseNode CaseNode::child(const std::string& key) const {
  auto c = optional_child(key);
  if (!c) throw CaseError(*file_, line_, child_key(key), "missing required key");
  return *c;
}

std::vector<CaseNode> CaseNode::elements() const {
  expect_sequence();
  std::vector<CaseNode> out;
  out.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) {
    const YAML::Node e = node_[i];
    out.emplace_back(e, file_, key_ + "[" + std::to_string(i) + "]", line_of(e.Mark(), line_));
  }
  return out;
}

void CaseNode::check_keys(const std::vector<std::string>& allowed) const {
  for (const auto& [k, node] : entries()) {
    if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    throw CaseError(*file_, node.line(), node.key(),
                    "unknown key " + quoted(k) + did_you_mean(k, allowed) + "; allowed keys: " + join(allowed));
  }
}

// ---- CaseNode: values ----

std::string CaseNode::scalar(const char* expected) const {
  if (!node_.IsScalar()) fail(std::string("expected ") + expected + ", got " + describe());
  return node_.Scalar();
}

void CaseNode::check_bound(double value, Bound bound, const std::string& shown) const {
  if (bound == Bound::positive && !(value > 0)) fail("must be positive, got " + shown);
  if (bound == Bound::non_negative && !(value >= 0)) fail("must not be negative, got " + shown);
}

double CaseNode::as_number(Bound bound) const {
  const std::string text = scalar("a number");
  double v = 0;
  if (!parse_double(text, v)) fail("expected a number, got " + quoted(text));
  check_bound(v, bound, format_number(v));
  return v;
}

long long CaseNode::as_integer(Bound bound) const {
  const std::string text = trim(scalar("an integer"));
  std::size_t start = !text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0;
  const bool digits = text.size() > start &&
                      std::all_of(text.begin() + static_cast<long>(start), text.end(),
                                  [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
  if (!digits) fail("expected an integer, got " + quoted(text));
  long long v = 0;
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);
  const auto r = std::from_chars(first, text.data() + text.size(), v);
  if (r.ec != std::errc()) fail("integer out of range: " + quoted(text));
  check_bound(static_cast<double>(v), bound, std::to_string(v));
  return v;
}

std::string CaseNode::as_string() const { return scalar("a string"); }

bool CaseNode::as_bool() const {
  const std::string text = scalar("true or false");
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    fail("expected true or false, got " + quoted(text));
  }
}

double CaseNode::as_quantity(Quantity q, Bound bound, std::string_view default_unit) const {
  const std::string name = std::string("a ") + quantity_name(q);
  const std::string text = scalar(name.c_str());
  double v = 0;
  try {
    v = parse_quantity(text, q, default_unit);
  } catch (const UnitError& e) {
    fail(e.what());
  }
  check_bound(v, bound, quoted(trim(text)));
  return v;
}

std::string CaseNode::as_enum(const std::vector<std::string>& allowed) const {
  const std::string word = trim(scalar(("one of: " + join(allowed)).c_str()));
  if (std::find(allowed.begin(), allowed.end(), word) == allowed.end())
    fail("unknown value " + quoted(word) + did_you_mean(word, allowed) + "; allowed: " + join(allowed));
  return word;
}

std::vector<double> CaseNode::as_numbers(std::size_t size, Bound bound) const {
  std::vector<double> out;
  for (const auto& e : expect_sequence(size).elements()) out.push_back(e.as_number(bound));
  return out;
}

// ---- CaseNode: keyed getters ----

double CaseNode::quantity(const std::string& key, Quantity q, Bound bound, std::string_view default_unit) const {
  return child(key).as_quantity(q, bound, default_unit);
}
double CaseNode::quantity_or(const std::string& key, Quantity q, double fallback, Bound bound,
                             std::string_view default_unit) const {
  const auto c = optional_child(key);
  return c ? c->as_quantity(q, bound, default_unit) : fallback;
}
std::optional<double> CaseNode::optional_quantity(const std::string& key, Quantity q, Bound bound,
                                                  std::string_view default_unit) const {
  const auto c = optional_child(key);
  if (!c) return std::nullopt;
  return c->as_quantity(q, bound, default_unit);
}
double CaseNode::number(const std::string& key, Bound bound) const { return child(key).as_number(bound); }
double CaseNode::number_or(const std::string& key, double fallback, Bound bound) const {
  const auto c = optional_child(key);
  return c ? c->as_number(bound) : fallback;
}
std::optional<double> CaseNode::optional_number(const std::string& key, Bound bound) const {
  const auto c = optional_child(key);
  if (!c) return std::nullopt;
  return c->as_number(bound);
}
long long CaseNode::integer(const std::string& key, Bound bound) const { return child(key).as_integer(bound); }
long long CaseNode::integer_or(const std::string& key, long long fallback, Bound bound) const {
  const auto c = optional_child(key);
  return c ? c->as_integer(bound) : fallback;
}
std::string CaseNode::string(const std::string& key) const { return child(key).as_string(); }
std::string CaseNode::string_or(const std::string& key, const std::string& fallback) const {
  const auto c = optional_child(key);
  return c ? c->as_string() : fallback;
}
bool CaseNode::boolean(const std::string& key) const { return child(key).as_bool(); }
bool CaseNode::boolean_or(const std::string& key, bool fallback) const {
  const auto c = optional_child(key);
  return c ? c->as_bool() : fallback;
}
std::string CaseNode::enumeration(const std::string& key, const std::vector<std::string>& allowed) const {
  return child(key).as_enum(allowed);
}
std::string CaseNode::enumeration_or(const std::string& key, const std::vector<std::string>& allowed,
                                     const std::string& fallback) const {
  const auto c = optional_child(key);
  return c ? c->as_enum(allowed) : fallback;
}

// ---- CaseReader ----

namespace {
CaseError yaml_error(const std::string& file, const YAML::Exception& e) {
  return CaseError(file, e.mark.is_null() ? 0 : e.mark.line + 1, "", "YAML syntax error: " + e.msg);
}
}  // namespace

CaseReader CaseReader::from_file(const std::string& path) {
  auto file = std::make_shared<const std::string>(path);
  try {
    return CaseReader(YAML::LoadFile(path), file);
  } catch (const YAML::BadFile&) {
    throw CaseError(path, 0, "", "cannot open the file");
  } catch (const YAML::Exception& e) {
    throw yaml_error(path, e);
  }
}

CaseReader CaseReader::from_string(const std::string& text, const std::string& file_name) {
  auto file = std::make_shared<const std::string>(file_name);
  try {
    return CaseReader(YAML::Load(text), file);
  } catch (const YAML::Exception& e) {
    throw yaml_error(file_name, e);
  }
}

CaseNode CaseReader::root() const { return CaseNode(root_, file_, "", line_of(root_.Mark(), 1)); }

}  // namespace oredem::io
