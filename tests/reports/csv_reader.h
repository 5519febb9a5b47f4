#pragma once
// A tiny RFC 4180 reader for the tests: records separated by CRLF (a lone LF is accepted too),
// fields by commas, fields in double quotes may hold commas, CR, LF and "" for a quote.
// Throws std::runtime_error on a malformed text (a quote inside an unquoted field, text after a
// closing quote, an unterminated quoted field).
#include <stdexcept>
#include <string>
#include <vector>

namespace clearstep::test {

using CsvRow = std::vector<std::string>;

inline std::vector<CsvRow> parseCsv(const std::string& text) {
  std::vector<CsvRow> rows;
  CsvRow row;
  std::string field;
  std::size_t i = 0;
  bool field_started = false;  // something (even an empty quoted field) was read for this field
  const auto endField = [&]() {
    row.push_back(field);
    field.clear();
    field_started = false;
  };
  const auto endRow = [&]() {
    endField();
    rows.push_back(row);
    row.clear();
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '"') {
      if (!field.empty() || field_started)
        throw std::runtime_error("parseCsv(): quote inside an unquoted field at byte " +
                                 std::to_string(i));
      ++i;
      field_started = true;
      for (;;) {
        if (i >= text.size()) throw std::runtime_error("parseCsv(): unterminated quoted field");
        if (text[i] == '"') {
          if (i + 1 < text.size() && text[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field += text[i++];
      }
      if (i < text.size() && text[i] != ',' && text[i] != '\r' && text[i] != '\n')
        throw std::runtime_error("parseCsv(): text after a closing quote at byte " +
                                 std::to_string(i));
      continue;
    }
    if (c == ',') {
      endField();
      ++i;
      continue;
    }
    if (c == '\r' || c == '\n') {
      endRow();
      i += (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ? 2 : 1;
      continue;
    }
    field += c;
    field_started = true;
    ++i;
  }
  if (field_started || !row.empty()) endRow();
  return rows;
}

}  // namespace clearstep::test
