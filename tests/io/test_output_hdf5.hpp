#pragma once
// Helpers of the io output and checkpoint tests: a fresh temporary folder, reading datasets back
// with the HDF5 C API, and a minimal XML reader for the XDMF sidecars.

#include <hdf5.h>
#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace oredem_test_io {

/// \brief A fresh, empty folder under the system temp dir, removed on destruction.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    path = std::filesystem::temp_directory_path() / ("oredem-" + tag + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

/// \brief A dataset read back: its dimensions and its values converted to double or int64.
struct Dataset {
  std::vector<hsize_t> dims;
  std::vector<double> doubles;
  std::vector<std::int64_t> ints;
  std::size_t size() const {
    std::size_t n = 1;
    for (hsize_t d : dims) n *= d;
    return n;
  }
};

/// \brief Reads dataset \p name (a path inside the file) of \p file; throws if absent.
inline Dataset read_dataset(const std::string& file, const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + file);
  const hid_t set = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  if (set < 0) {
    H5Fclose(f);
    throw std::runtime_error("no dataset " + name + " in " + file);
  }
  const hid_t space = H5Dget_space(set);
  Dataset d;
  d.dims.resize(H5Sget_simple_extent_ndims(space));
  H5Sget_simple_extent_dims(space, d.dims.data(), nullptr);
  const hid_t type = H5Dget_type(set);
  if (d.size() > 0) {
    if (H5Tget_class(type) == H5T_FLOAT) {
      d.doubles.resize(d.size());
      H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.doubles.data());
    } else {
      d.ints.resize(d.size());
      H5Dread(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.ints.data());
    }
  }
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(set);
  H5Fclose(f);
  return d;
}

/// \brief Reads a scalar double attribute of an object (group) of a file.
inline double read_double_attribute(const std::string& file, const std::string& object, const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t a = H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  double value = -1;
  H5Aread(a, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(a);
  H5Fclose(f);
  return value;
}

/// \brief An XML element: name, attributes, text, children.
struct XmlElement {
  std::string name, text;
  std::map<std::string, std::string> attributes;
  std::vector<std::unique_ptr<XmlElement>> children;
  /// \brief Children named \p child.
  std::vector<const XmlElement*> all(const std::string& child) const {
    std::vector<const XmlElement*> out;
    for (const auto& c : children)
      if (c->name == child) out.push_back(c.get());
    return out;
  }
  /// \brief The only child named \p child; throws if there is not exactly one.
  const XmlElement& one(const std::string& child) const {
    const auto a = all(child);
    if (a.size() != 1) throw std::runtime_error(name + " has " + std::to_string(a.size()) + " <" + child + ">");
    return *a[0];
  }
  const std::string& at(const std::string& attribute) const {
    auto it = attributes.find(attribute);
    if (it == attributes.end()) throw std::runtime_error(name + " has no attribute " + attribute);
    return it->second;
  }
};

/// \brief Parses well-formed XML (prolog, DOCTYPE, comments, elements, double-quoted attributes,
/// text); throws std::runtime_error on anything malformed (unclosed or mismatched tags, text
/// after the root, bad attribute syntax).
inline std::unique_ptr<XmlElement> parse_xml(const std::string& s) {
  std::size_t i = 0;
  auto fail = [&](const std::string& what) { throw std::runtime_error("XML at " + std::to_string(i) + ": " + what); };
  auto skip_space = [&] {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  };
  auto skip_until = [&](const std::string& end) {
    const std::size_t j = s.find(end, i);
    if (j == std::string::npos) fail("unterminated, expected " + end);
    i = j + end.size();
  };
  auto read_name = [&] {
    const std::size_t b = i;
    while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_' || s[i] == ':' || s[i] == '-' || s[i] == '.')) ++i;
    if (i == b) fail("expected a name");
    return s.substr(b, i - b);
  };
  std::unique_ptr<XmlElement> root;
  std::vector<XmlElement*> open;
  while (true) {
    if (open.empty()) skip_space();
    if (i >= s.size()) break;
    if (s.compare(i, 5, "<?xml") == 0) {
      skip_until("?>");
    } else if (s.compare(i, 4, "<!--") == 0) {
      skip_until("-->");
    } else if (s.compare(i, 9, "<!DOCTYPE") == 0) {
      skip_until(">");
    } else if (s.compare(i, 2, "</") == 0) {
      i += 2;
      const std::string name = read_name();
      skip_space();
      if (i >= s.size() || s[i] != '>') fail("expected > in closing tag");
      ++i;
      if (open.empty() || open.back()->name != name) fail("mismatched closing tag " + name);
      open.pop_back();
    } else if (s[i] == '<') {
      ++i;
      auto e = std::make_unique<XmlElement>();
      e->name = read_name();
      while (true) {
        skip_space();
        if (i >= s.size()) fail("unterminated tag");
        if (s[i] == '>' || s.compare(i, 2, "/>") == 0) break;
        const std::string key = read_name();
        skip_space();
        if (i >= s.size() || s[i] != '=') fail("expected = after " + key);
        ++i;
        skip_space();
        if (i >= s.size() || s[i] != '"') fail("expected a quoted value for " + key);
        const std::size_t end = s.find('"', i + 1);
        if (end == std::string::npos) fail("unterminated value");
        if (!e->attributes.emplace(key, s.substr(i + 1, end - i - 1)).second) fail("duplicate attribute " + key);
        i = end + 1;
      }
      const bool empty = s[i] == '/';
      i += empty ? 2 : 1;
      XmlElement* raw = e.get();
      if (open.empty()) {
        if (root) fail("second root element");
        root = std::move(e);
      } else {
        open.back()->children.push_back(std::move(e));
      }
      if (!empty) open.push_back(raw);
    } else {
      if (open.empty()) fail("text outside the root element");
      const std::size_t end = s.find('<', i);
      open.back()->text += s.substr(i, end == std::string::npos ? std::string::npos : end - i);
      i = end == std::string::npos ? s.size() : end;
    }
  }
  if (!open.empty()) fail("unclosed element " + open.back()->name);
  if (!root) fail("no root element");
  return root;
}

inline std::unique_ptr<XmlElement> parse_xml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_xml(ss.str());
}

/// \brief Text without leading and trailing white space.
inline std::string trim(const std::string& t) {
  const std::size_t b = t.find_first_not_of(" \t\r\n"), e = t.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
}

/// \brief "12 3" -> {12, 3}.
inline std::vector<hsize_t> parse_dims(const std::string& d) {
  std::istringstream in(d);
  std::vector<hsize_t> out;
  hsize_t x;
  while (in >> x) out.push_back(x);
  return out;
}

}  // namespace oredem_test_io
