// Reads a record CSV (docs/conventions.md section 5) in tests: the `#` header block, the
// column names and the rows as numbers, by column name. Independent of the writer's code: it
// parses the text, so a writer that mislabels or misorders a column fails the tests using it.
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace softgrip::test {

struct RecordCsv {
  std::vector<std::string> block;  // the `# ...` lines, without "# "
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return i;
    return names.size();  // (out of range: at() in value() throws)
  }
  double value(std::size_t row, const std::string& name) const { return rows.at(row).at(col(name)); }
  std::string header() const {  // the column-name line
    std::string h;
    for (std::size_t i = 0; i < names.size(); ++i) h += (i ? "," : "") + names[i];
    return h;
  }
};

inline std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  return out;
}

inline RecordCsv readRecordCsv(const std::string& path) {
  RecordCsv r;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.rfind("# ", 0) == 0) r.block.push_back(line.substr(2));
  r.names = csvFields(line);
  while (std::getline(in, line)) {
    std::vector<double> v;
    for (const std::string& f : csvFields(line)) v.push_back(std::stod(f));
    r.rows.push_back(std::move(v));
  }
  return r;
}

}  // namespace softgrip::test
