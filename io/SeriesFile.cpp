#include "io/SeriesFile.hpp"

#include <cstdio>
#include <stdexcept>

namespace oredem {

SeriesFile::SeriesFile(const std::string& path, const std::vector<std::string>& columns, long long keep_rows)
    : path_(path), width_(columns.size() + 1) {
  std::string header = "time_s";
  for (const std::string& c : columns) {
    if (c.empty() || c.find_first_of(",\"\n\r") != std::string::npos)
      throw std::invalid_argument(path + ": invalid column name '" + c + "'");
    header += "," + c;
  }
  std::vector<std::string> kept;
  if (keep_rows >= 0) {
    std::ifstream in(path);
    std::string line;
    if (!in || !std::getline(in, line)) throw std::runtime_error("cannot resume " + path + ": missing or empty");
    if (line != header) throw std::runtime_error("cannot resume " + path + ": its columns differ from this case's");
    while (static_cast<long long>(kept.size()) < keep_rows && std::getline(in, line)) kept.push_back(line);
    if (static_cast<long long>(kept.size()) < keep_rows)
      throw std::runtime_error("cannot resume " + path + ": it has fewer rows than the checkpoint recorded");
  }
  out_.open(path, std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + path);
  out_ << header << '\n';
  for (const std::string& l : kept) out_ << l << '\n';
  out_.flush();
  rows_ = static_cast<long long>(kept.size());
}

void SeriesFile::write(const std::vector<double>& values) {
  if (values.size() != width_)
    throw std::invalid_argument(path_ + ": a row of " + std::to_string(values.size()) + " values for " +
                                std::to_string(width_) + " columns (time_s included)");
  char buf[32];
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.17g", values[i]);
    out_ << (i ? "," : "") << buf;
  }
  out_ << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error("error writing " + path_);
  ++rows_;
}

}  // namespace oredem
