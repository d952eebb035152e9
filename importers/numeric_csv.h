#pragma once
// A strict reader of numeric CSV files as real robot datasets publish them: a header line naming
// the columns, then one row of numbers per sample. Used by the importers (importers/borealtc.h);
// the TrialLog's own CSVs are read by triallog/.
#include <stdexcept>
#include <string>
#include <vector>

namespace lagr::importers {

/// A problem in an input file; what() is "file[:line[:col]]: error: message".
class ImportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The requested columns of a numeric CSV, in the order asked for.
struct NumericTable {
  std::string path;
  std::vector<std::string> columns;      ///< the requested names
  std::vector<std::vector<double>> col;  ///< col[c][row]
  std::vector<int> line;                 ///< line of each row in the file (header = line 1)
  size_t rows() const { return line.size(); }
};

/// Reads `path`: line 1 is the header (comma-separated names, extra columns allowed, order
/// free), every other non-blank line a row of as many fields as the header, each a finite number
/// (strtod syntax; "nan", "inf", "" are errors). The first column in `required` is the time: it
/// must increase strictly from row to row. Throws ImportError naming the file, line and column:
///   "P:1: error: file is empty (expected a header with columns time, wx, ...)"
///   "P:1: error: missing column 'wz' (header: time,wx,wy)"
///   "P:N: error: expected 7 fields, got 6"
///   "P:N:C: error: column 'ax': expected a finite number, got 'nan'"
///   "P:N: error: time 1.5 does not increase (previous row, line N-1: 1.5)"
///   "P:2: error: no data rows"
NumericTable ReadNumericCsv(const std::string& path, const std::vector<std::string>& required);

}  // namespace lagr::importers
