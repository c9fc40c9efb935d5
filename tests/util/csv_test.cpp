// util/csv.h: the RFC 4180 fields every CSV writer of acc-attack uses, and the reader of its
// own CSV files (issue 19).
#include <gtest/gtest.h>

#include <sstream>

#include "util/csv.h"
#include "util/error.h"

namespace accattack {
namespace {

TEST(Csv, QuotesOnlyWhatNeedsIt) {
  EXPECT_EQ(CsvField("v2"), "v2");
  EXPECT_EQ(CsvField(""), "");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvField("cr\r"), "\"cr\r\"");
  std::string line = "1,";
  AppendCsvField(line, "x,y");
  EXPECT_EQ(line, "1,\"x,y\"");
}

TEST(Csv, ReaderReadsBackWhatTheWriterWrote) {
  const std::vector<std::string> fields = {"plain", "a,b", "q\"uote", "multi\nline\nfield", "",
                                           "crlf\r\nin quotes", "\"\""};
  std::string text = "h1,h2\n";
  for (const auto& f : fields) {
    AppendCsvField(text, f);
    text += ",end\r\n";  // a CRLF record end is dropped
  }
  std::istringstream in(text);
  CsvReader reader(in, "t.csv");
  std::vector<std::string> cells;
  ASSERT_TRUE(reader.Next(cells));
  EXPECT_EQ(cells, (std::vector<std::string>{"h1", "h2"}));
  long line = 2;
  for (const auto& f : fields) {
    ASSERT_TRUE(reader.Next(cells));
    EXPECT_EQ(cells, (std::vector<std::string>{f, "end"}));
    EXPECT_EQ(reader.line(), line);
    line += 1 + static_cast<long>(std::count(f.begin(), f.end(), '\n'));
  }
  EXPECT_FALSE(reader.Next(cells));
}

TEST(Csv, UnterminatedQuoteIsAnError) {
  std::istringstream in("a,b\n1,\"open\n2,3\n");
  CsvReader reader(in, "t.csv");
  std::vector<std::string> cells;
  ASSERT_TRUE(reader.Next(cells));
  try {
    reader.Next(cells);
    ADD_FAILURE() << "read an unterminated field";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "t.csv:2: unterminated quoted field");
  }
}

}  // namespace
}  // namespace accattack
