#pragma once
// Private to clearstep::reports: locale-independent number formatting and the escaping rules
// of the output formats (HTML, XML, CSV).
#include <cstddef>
#include <string>
#include <string_view>

namespace clearstep::reports_detail {

/** Shortest round-trip decimal form of v ('.' decimal point whatever the locale; "inf",
 *  "-inf", "nan" for non-finite values; exponent notation where it is shorter, e.g. 1e-07). */
std::string formatNumber(double v);

/** v with exactly `decimals` digits after the '.', locale-independent; non-finite as above. */
std::string formatFixed(double v, int decimals);

/** Text with & < > " ' replaced by character references (safe in element content and in
 *  quoted attribute values of HTML and XML). Control characters other than tab, LF and CR
 *  (not allowed in XML 1.0) become U+FFFD; invalid UTF-8 bytes become U+FFFD too. */
std::string escapeXml(std::string_view text);

/** One CSV field per RFC 4180: quoted (with "" for ") when it contains a comma, a quote, CR,
 *  LF, or leading/trailing space; otherwise as is. */
std::string csvField(std::string_view text);

/** Makes a JSON text safe to embed inside an HTML <script> element: every '<', '>' and '&'
 *  (which in JSON can only occur inside strings) becomes a \u escape. */
std::string jsonForScript(std::string_view json);

/** Makes JavaScript source safe inside an HTML <script> element: "</script" and "<!--"
 *  (case-insensitive) get a backslash after the '<'. Correct for occurrences inside string
 *  literals, comments and regular expressions, where "\/" and "\!" mean "/" and "!". */
std::string jsForScript(std::string_view js);

/** Standard base64 (RFC 4648, with padding) of raw bytes. */
std::string base64(const unsigned char* data, std::size_t size);

}  // namespace clearstep::reports_detail
