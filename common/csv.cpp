#include "common/csv.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/files.hpp"

namespace gbmlab {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split_cells(std::string_view line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    cells.emplace_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

}  // namespace

std::optional<double> parse_finite(std::string_view text) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

CsvTable CsvTable::read(const std::filesystem::path& path) {
  return parse(read_file(path), path.string());
}

CsvTable CsvTable::parse(std::string_view text, std::string label) {
  CsvTable table;
  table.file_ = std::move(label);
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte-order mark is not part of the first column's name
  std::size_t line_no = 0, pos = 0;
  while (pos <= text.size()) {
    const auto eol = text.find('\n', pos);
    const auto raw = text.substr(pos, eol == std::string_view::npos ? std::string_view::npos : eol - pos);
    pos = eol == std::string_view::npos ? text.size() + 1 : eol + 1;
    ++line_no;
    const auto line = trim(raw);
    if (line.empty()) continue;
    if (line.front() == '#') {
      if (table.header_.empty()) table.comments_.emplace_back(trim(line.substr(1)));
      continue;
    }
    if (line.find('"') != std::string_view::npos)
      throw_input_error(table.file_, line_no, "", "quoted CSV cells are not supported");
    auto cells = split_cells(line);
    if (table.header_.empty()) {
      for (std::size_t c = 0; c < cells.size(); ++c) {
        if (cells[c].empty()) throw_input_error(table.file_, line_no, "", "empty column name in header");
        for (std::size_t d = 0; d < c; ++d)
          if (cells[d] == cells[c]) throw_input_error(table.file_, line_no, cells[c], "duplicate column");
      }
      table.header_ = std::move(cells);
      table.header_line_ = line_no;
      continue;
    }
    if (cells.size() != table.header_.size())
      throw_input_error(table.file_, line_no, "", "expected {} cells (as in the header on line {}), found {}",
                        table.header_.size(), table.header_line_, cells.size());
    table.rows_.push_back({line_no, std::move(cells)});
  }
  if (table.header_.empty()) throw_input_error(table.file_, 0, "", "no header row (file is empty or all comments)");
  return table;
}

std::optional<std::size_t> CsvTable::find_column(std::string_view name) const {
  for (std::size_t c = 0; c < header_.size(); ++c)
    if (header_[c] == name) return c;
  return std::nullopt;
}

std::size_t CsvTable::column(std::string_view name) const {
  if (auto c = find_column(name)) return *c;
  throw_input_error(file_, header_line_, std::string(name), "missing column (header has: {})",
                    fmt::join(header_, ", "));
}

void CsvTable::fail(const CsvRow& row, std::size_t col, const std::string& why) const {
  throw_input_error(file_, row.line, header_.at(col), why);
}

double CsvTable::number(const CsvRow& row, std::size_t col) const {
  const auto& cell = row.cells.at(col);
  if (cell.empty()) fail(row, col, "empty cell, a number is required");
  if (auto v = parse_finite(cell)) return *v;
  fail(row, col, fmt::format("not a finite number: '{}'", cell));
}

std::optional<double> CsvTable::optional_number(const CsvRow& row, std::size_t col) const {
  if (row.cells.at(col).empty()) return std::nullopt;
  return number(row, col);
}

std::string csv_line(const std::vector<std::string>& cells) {
  return fmt::format("{}\n", fmt::join(cells, ","));
}

std::string csv_number(double value) {
  if (!std::isfinite(value)) return "";
  return fmt::format("{}", value);
}

}  // namespace gbmlab
