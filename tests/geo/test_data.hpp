// test_data.hpp: reads the reference CSV files of tests/data (comment lines start with '#') for the
// tests.
#pragma once

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace gyrorts::geo::test {

// One CSV row, addressed by column name.
using csv_row = std::map<std::string, std::string>;

inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) out.push_back(cell);
  return out;
}

// Rows of a CSV under GYRORTS_TEST_DATA_DIR: the first non-comment line names the columns.
inline std::vector<csv_row> read_reference_csv(const std::string& file) {
  const std::string path = std::string(GYRORTS_TEST_DATA_DIR) + "/" + file;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<std::string> header;
  std::vector<csv_row> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    if (cells.size() != header.size())
      throw std::runtime_error("ragged row in " + path + ": " + line);
    csv_row row;
    for (std::size_t i = 0; i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

inline double number(const csv_row& row, const std::string& column) {
  return std::stod(row.at(column));
}

}  // namespace gyrorts::geo::test
