#pragma once
/// readCsvColumns: a CSV table of numbers with a header line, read by column name. The one reader
/// of the CSV files granpile is given (a grains file, a run's particles.csv and contacts.csv).

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace granpile {

/// The columns of a table, each as many numbers as the table has lines.
struct CsvColumns {
  std::string file;                                 ///< the path, for messages
  std::map<std::string, std::vector<double>> data;  ///< by column name
  std::vector<long> line;                           ///< the file's line of each row (from 2)
  std::size_t rows() const { return line.size(); }
  bool has(const std::string& name) const { return data.contains(name); }
  /// Column `name`'s values; a column that is not there reads as `absent` in every row.
  std::vector<double> column(const std::string& name, double absent = 0.0) const;
  /// "file:line" of row k.
  std::string where(std::size_t row) const;
};

/// The table of `path` (`what` names it in messages: "grains file", "particles.csv"). Every
/// `required` column must be in the header; other columns are read too. Throws InputError naming
/// the file, line and column of a missing column, a line with another number of values, or a
/// value that is not a finite number.
CsvColumns readCsvColumns(const std::filesystem::path& path, std::string_view what,
                          const std::vector<std::string>& required);

}  // namespace granpile
