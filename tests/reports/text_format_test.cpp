// The private formatting and escaping helpers of the report writers (reports/src/text_format.h):
// RFC 4648 base64 test vectors, XML escaping of markup, control characters and invalid UTF-8,
// RFC 4180 quoting, and the guards for text inside <script> elements.
#include "../../reports/src/text_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace clearstep::reports_detail {
namespace {

std::string b64(const std::string& s) {
  return base64(reinterpret_cast<const unsigned char*>(s.data()), s.size());
}

TEST(TextFormat, Base64MatchesRfc4648TestVectors) {
  EXPECT_EQ(b64(""), "");
  EXPECT_EQ(b64("f"), "Zg==");
  EXPECT_EQ(b64("fo"), "Zm8=");
  EXPECT_EQ(b64("foo"), "Zm9v");
  EXPECT_EQ(b64("foob"), "Zm9vYg==");
  EXPECT_EQ(b64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(b64(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(TextFormat, NumbersAreShortestRoundTripAndLocaleFree) {
  EXPECT_EQ(formatNumber(0.1), "0.1");
  EXPECT_EQ(formatNumber(-0.0021), "-0.0021");
  EXPECT_EQ(std::stod(formatNumber(0.1 + 0.2)), 0.1 + 0.2);
  EXPECT_EQ(formatNumber(HUGE_VAL), "inf");
  EXPECT_EQ(formatNumber(-HUGE_VAL), "-inf");
  EXPECT_EQ(formatNumber(std::nan("")), "nan");
  EXPECT_EQ(formatFixed(2.345, 1), "2.3");     // 2.345 is 2.34499999... in binary
  EXPECT_EQ(formatFixed(-0.0001, 2), "0.00");  // no "-0.00"
  EXPECT_EQ(formatFixed(-1.5, 0), "-2");
}

TEST(TextFormat, XmlEscapesMarkupControlCharactersAndBadUtf8) {
  EXPECT_EQ(escapeXml("<a href=\"x\">&'</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
  EXPECT_EQ(escapeXml("tab\tlf\ncr\r"), "tab\tlf\ncr\r");
  EXPECT_EQ(escapeXml(std::string("a\x01"
                                  "b\x1f",
                                  4)),
            "a\xEF\xBF\xBD"
            "b\xEF\xBF\xBD");
  EXPECT_EQ(escapeXml("λ 50 × 150 mm"), "λ 50 × 150 mm");        // valid UTF-8 kept
  EXPECT_EQ(escapeXml("\xC3"), "\xEF\xBF\xBD");                  // truncated sequence
  EXPECT_EQ(escapeXml("\xC0\xAF"), "\xEF\xBF\xBD\xEF\xBF\xBD");  // overlong '/'
  EXPECT_EQ(escapeXml("\xED\xA0\x80"), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // surrogate
}

TEST(TextFormat, CsvQuotesOnlyWhenNeeded) {
  EXPECT_EQ(csvField("plain"), "plain");
  EXPECT_EQ(csvField(""), "");
  EXPECT_EQ(csvField("a,b"), "\"a,b\"");
  EXPECT_EQ(csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csvField("two\r\nlines"), "\"two\r\nlines\"");
  EXPECT_EQ(csvField(" padded"), "\" padded\"");
}

TEST(TextFormat, ScriptContentCannotCloseItsElement) {
  EXPECT_EQ(jsonForScript(R"({"a":"</script><b>&"})"),
            R"({"a":"\u003c/script\u003e\u003cb\u003e\u0026"})");
  EXPECT_EQ(jsForScript("var s = '</SCRIPT>'; // <!-- x"), "var s = '<\\/SCRIPT>'; // <\\!-- x");
  EXPECT_EQ(jsForScript("a < b && c </scripts"), "a < b && c <\\/scripts");
}

}  // namespace
}  // namespace clearstep::reports_detail
