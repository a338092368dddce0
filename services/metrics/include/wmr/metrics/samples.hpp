#pragma once
// The 10 ms sample table of a run (samples.csv) and its text format. Pure: streams only.

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

namespace wmr::metrics {

/// One row of samples.csv, SI units: the plant's state at t and the command computed at t
/// (held over [t, t + period)).
struct SampleRow {
  double t{0}, x{0}, y{0}, phi{0}, xw{0}, yw{0}, l{0}, v{0}, w{0}, w_rw{0}, w_lw{0};
  double e1{0}, e2{0}, e3{0}, s1{0}, s2{0}, tau_r{0}, tau_l{0}, ldot{0}, v_weld{0};
};

/// "t,x,y,phi,xw,yw,l,v,w,w_rw,w_lw,e1,e2,e3,s1,s2,tau_r,tau_l,ldot,v_weld"
const std::string& CsvHeader();

/// Writes the header and the rows, each double in its shortest form that reads back exactly.
void WriteCsv(std::ostream& out, const std::vector<SampleRow>& rows);
/// Appends one row (no header); for writers that stream.
void WriteCsvRow(std::ostream& out, const SampleRow& row);

/// Room for one row of FormatCsvRow: 20 numbers of at most 24 characters, their commas and the
/// newline, and the formatter's scratch bytes after the last number.
inline constexpr std::size_t kCsvRowMaxChars = 20 * 25 + 40;
/// The bytes WriteCsvRow writes for `row`, at `out` (kCsvRowMaxChars writable); returns their
/// end. For writers that keep their own buffer.
char* FormatCsvRow(const SampleRow& row, char* out);

/// Reads a table written by WriteCsv. Throws std::runtime_error with the line number on a
/// wrong header, a short row or a field that is not a number.
std::vector<SampleRow> ReadCsv(std::istream& in);

}  // namespace wmr::metrics
