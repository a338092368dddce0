#include "wmr/metrics/samples.hpp"

#include <array>
#include <charconv>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "wmr/metrics/shortest_double.hpp"

namespace wmr::metrics {
namespace {

constexpr std::size_t kFields = 20;

std::array<double*, kFields> Fields(SampleRow& r) {
  return {&r.t,    &r.x,  &r.y,  &r.phi, &r.xw, &r.yw, &r.l,     &r.v,     &r.w,    &r.w_rw,
          &r.w_lw, &r.e1, &r.e2, &r.e3,  &r.s1, &r.s2, &r.tau_r, &r.tau_l, &r.ldot, &r.v_weld};
}

}  // namespace

const std::string& CsvHeader() {
  static const std::string header =
      "t,x,y,phi,xw,yw,l,v,w,w_rw,w_lw,e1,e2,e3,s1,s2,tau_r,tau_l,ldot,v_weld";
  return header;
}

char* FormatCsvRow(const SampleRow& row, char* out) {
  SampleRow copy = row;
  char* p = out;
  bool first = true;
  for (double* f : Fields(copy)) {
    if (!first) *p++ = ',';
    first = false;
    p = FormatShortest(*f, p);  // the bytes of std::to_chars, faster
  }
  *p++ = '\n';
  return p;
}

void WriteCsvRow(std::ostream& out, const SampleRow& row) {
  char buf[kCsvRowMaxChars];
  out.write(buf, FormatCsvRow(row, buf) - buf);
}

void WriteCsv(std::ostream& out, const std::vector<SampleRow>& rows) {
  out << CsvHeader() << '\n';
  for (const SampleRow& r : rows) WriteCsvRow(out, r);
}

std::vector<SampleRow> ReadCsv(std::istream& in) {
  std::string line;
  if (!std::getline(in, line) || line != CsvHeader()) {
    throw std::runtime_error("samples.csv line 1: expected the header '" + CsvHeader() + "'");
  }
  std::vector<SampleRow> rows;
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    SampleRow r;
    const char* p = line.data();
    const char* end = line.data() + line.size();
    std::size_t i = 0;
    for (double* f : Fields(r)) {
      const auto [next, ec] = std::from_chars(p, end, *f);
      if (ec != std::errc()) {
        throw std::runtime_error("samples.csv line " + std::to_string(line_no) + ": field " +
                                 std::to_string(i + 1) + " is not a number");
      }
      p = next;
      ++i;
      if (i < kFields) {
        if (p == end || *p != ',') {
          throw std::runtime_error("samples.csv line " + std::to_string(line_no) +
                                   ": expected 20 fields");
        }
        ++p;
      }
    }
    if (p != end) {
      throw std::runtime_error("samples.csv line " + std::to_string(line_no) +
                               ": more than 20 fields");
    }
    rows.push_back(r);
  }
  return rows;
}

}  // namespace wmr::metrics
