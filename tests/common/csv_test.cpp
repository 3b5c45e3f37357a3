#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <string>

#include "common/csv.hpp"
#include "common/error.hpp"

using gbmlab::CsvTable;
using gbmlab::InputError;

namespace {
std::string message_of(const std::string& text) {
  try {
    const auto table = CsvTable::parse(text, "in.csv");
    const auto c = table.column("x");
    for (const auto& row : table.rows()) (void)table.number(row, c);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("csv: comments before the header are kept as provenance, blank lines skipped") {
  const auto t = CsvTable::parse("# source: lab\n# basis: reported\n\nx, y\n1, 2\n\n 3 ,4\n", "in.csv");
  CHECK(t.comments() == std::vector<std::string>{"source: lab", "basis: reported"});
  REQUIRE(t.rows().size() == 2);
  CHECK(t.rows()[1].line == 7);
  CHECK(t.number(t.rows()[1], t.column("x")) == 3.0);
  CHECK(t.number(t.rows()[0], t.column("y")) == 2.0);
}

TEST_CASE("csv: bad cells are reported with file, line and column") {
  CHECK(message_of("x\n1\nabc\n") == "in.csv:3: x: not a finite number: 'abc'");
  CHECK(message_of("x\nnan\n") == "in.csv:2: x: not a finite number: 'nan'");
  CHECK(message_of("x\n-inf\n") == "in.csv:2: x: not a finite number: '-inf'");
  CHECK(message_of("x\n1.5e3x\n") == "in.csv:2: x: not a finite number: '1.5e3x'");
  CHECK(message_of("x\n\n,\n").find("in.csv:3:") == 0);
  CHECK(message_of("y\n1\n").find("in.csv:1: x: missing column") == 0);
  CHECK(message_of("x,y\n1\n").find("in.csv:2: expected 2 cells") == 0);
  CHECK(message_of("x\n\"1\"\n").find("quoted") != std::string::npos);
  CHECK(message_of("# only comments\n").find("no header") != std::string::npos);
  CHECK(message_of("x,x\n1,2\n").find("duplicate column") != std::string::npos);
}

TEST_CASE("csv: optional numbers and numeric edge cases") {
  const auto t = CsvTable::parse("x,E\n+2,\n-0.5,1e-3\n", "in.csv");
  CHECK(t.number(t.rows()[0], 0) == 2.0);
  CHECK_FALSE(t.optional_number(t.rows()[0], 1).has_value());
  CHECK(t.optional_number(t.rows()[1], 1).value() == approx(1e-3));
  CHECK(gbmlab::csv_number(0.1) == "0.1");
  CHECK(gbmlab::csv_number(std::numeric_limits<double>::quiet_NaN()).empty());
}
