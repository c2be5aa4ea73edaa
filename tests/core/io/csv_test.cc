// Tests of the CSV reader: splitting, quoting, comments, header lookup, numbers, and each bad-input message.
#include "core/io/csv.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using test::ErrorOf;

std::string WriteFile(const std::string& name, const std::string& text) {
  return test::WriteTestFile(std::string(RECKON_TEST_TMP) + "/csv_" + name, text);
}

TEST(CsvTest, SplitsQuotedAndPlainFieldsAndSkipsCommentsAndBlankLines) {
  const std::string path = WriteFile("basic.csv",
                                     "# a comment before the header\n"
                                     "\"Time (s)\",name,value\r\n"
                                     "\n"
                                     "1.5,\"a, b\",-2e3\r\n"
                                     "# a comment between rows\n"
                                     "2.5,\"say \"\"hi\"\"\",+7\n"
                                     "   \n"
                                     "3.5,,NaN");  // No final newline, as phyphox writes it.
  CsvReader csv(path);
  ASSERT_EQ(csv.header().size(), 3u);
  EXPECT_EQ(csv.header()[0], "Time (s)");
  EXPECT_EQ(csv.RequireColumn("value"), 2u);

  ASSERT_TRUE(csv.NextRow());
  EXPECT_EQ(csv.line(), 4u);
  EXPECT_EQ(csv.Field(1), "a, b");
  EXPECT_EQ(csv.Number(0), 1.5);
  EXPECT_EQ(csv.Number(2), -2000.0);

  ASSERT_TRUE(csv.NextRow());
  EXPECT_EQ(csv.line(), 6u);
  EXPECT_EQ(csv.Field(1), "say \"hi\"");
  EXPECT_EQ(csv.Number(2), 7.0);

  ASSERT_TRUE(csv.NextRow());
  EXPECT_EQ(csv.line(), 8u);
  EXPECT_TRUE(std::isnan(csv.Number(1)));  // Empty = missing.
  EXPECT_TRUE(std::isnan(csv.Number(2)));  // NaN = missing.
  EXPECT_FALSE(csv.NextRow());
}

TEST(CsvTest, HeaderLookupIsExactAndCandidatesGoInOrder) {
  const std::string path = WriteFile("header.csv", "X (m/s^2),x,Acceleration x (m/s^2)\n1,2,3\n");
  CsvReader csv(path);
  EXPECT_EQ(csv.FindColumn("x"), 1);
  EXPECT_EQ(csv.FindColumn("X"), -1);  // Case-sensitive.
  EXPECT_EQ(csv.FindAnyColumn({"Acceleration x (m/s^2)", "X (m/s^2)"}), 2);
  EXPECT_EQ(csv.FindAnyColumn({"nope", "X (m/s^2)"}), 0);
  EXPECT_EQ(csv.FindAnyColumn({"nope", "neither"}), -1);
  const std::string message = ErrorOf([&] { csv.RequireAnyColumn({"nope", "neither"}); });
  EXPECT_NE(message.find("'nope' or 'neither'"), std::string::npos) << message;
}

TEST(CsvTest, NumbersAgreeWithTheirDecimalMeaning) {
  double v = 0.0;
  ASSERT_TRUE(ParseCsvNumber("1.004350185E-1", &v));
  EXPECT_EQ(v, 0.1004350185);
  ASSERT_TRUE(ParseCsvNumber("1700000000.02", &v));
  EXPECT_EQ(v, 1700000000.02);
  ASSERT_TRUE(ParseCsvNumber(" 3.25 ", &v));
  EXPECT_EQ(v, 3.25);
  ASSERT_TRUE(ParseCsvNumber("NA", &v));
  EXPECT_TRUE(std::isnan(v));
  ASSERT_TRUE(ParseCsvNumber("nan", &v));
  EXPECT_TRUE(std::isnan(v));
  EXPECT_FALSE(ParseCsvNumber("abc", &v));
  EXPECT_FALSE(ParseCsvNumber("1.5x", &v));
  EXPECT_FALSE(ParseCsvNumber("inf", &v));
  EXPECT_FALSE(ParseCsvNumber("1e999", &v));
  EXPECT_FALSE(ParseCsvNumber("+-1", &v));
}

// The plain decimals read without std::from_chars (ParsePlainDecimal in csv.cc) against from_chars itself, bit for
// bit: every digit count from 1 to 17 (past the 15 the direct path takes), every split into integer and fraction,
// both signs, leading and trailing zeros, and the shapes it hands back ("1.", ".5", an exponent, blanks).
TEST(CsvTest, PlainDecimalsAreTheBitsOfFromChars) {
  const auto expect_from_chars_bits = [](const std::string& text) {
    double expected = 0.0, got = 0.0;
    const char* last = text.data() + text.size();
    const char* first = text.data() + (text[0] == '+' ? 1 : 0);
    const auto [ptr, ec] = std::from_chars(first, last, expected);
    ASSERT_TRUE(ec == std::errc() && ptr == last) << text;
    ASSERT_TRUE(ParseCsvNumber(text, &got)) << text;
    EXPECT_EQ(0, std::memcmp(&expected, &got, sizeof got)) << text << ": " << expected << " vs " << got;
  };
  std::uint64_t state = 2026;
  const auto next_digit = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<char>('0' + (state >> 33) % 10);
  };
  for (int digits = 1; digits <= 17; ++digits) {
    for (int decimals = 0; decimals < digits; ++decimals) {
      for (int trial = 0; trial < 200; ++trial) {
        std::string number;
        for (int d = 0; d < digits; ++d) number += next_digit();
        if (decimals > 0) number.insert(number.size() - static_cast<std::size_t>(decimals), ".");
        expect_from_chars_bits(number);
        expect_from_chars_bits("-" + number);
      }
    }
  }
  for (const char* text : {"0", "-0", "-0.0", "0.000000000000001", "999999999999999", "-99999999999999.9",
                           "9999999999999999", "0000000000000000.5", "1.", ".5", "-.5", "1e3", "1.5E-7", "+2.25",
                           "1700038800.0", "-686.32", "0.1", "0.3", "2.675"}) {
    expect_from_chars_bits(text);
  }
}

// Empty fields past the header are trailing separators and pass; a value there (a separator too many earlier in
// the row, shifting the values after it) stops at its line.
TEST(CsvTest, AValuePastTheHeadersColumnsIsRefusedAtItsLine) {
  const std::string path = WriteFile("extra.csv", "time,x\n1,2,\n2,3, ,\n3,4,5\n");
  CsvReader csv(path);
  ASSERT_TRUE(csv.NextRow());
  EXPECT_EQ(csv.Number(1), 2.0);
  ASSERT_TRUE(csv.NextRow());
  EXPECT_EQ(csv.Number(1), 3.0);
  const std::string message = ErrorOf([&] { csv.NextRow(); });
  EXPECT_NE(message.find(path + ":4: the row has 3 fields, the header 2 columns, and field 3 ('5') has no column"),
            std::string::npos)
      << message;
}

TEST(CsvTest, AColumnNamedTwiceIsRefusedWhenItIsLookedUp) {
  const std::string path = WriteFile("twice.csv", "time,x,y,x,note,note\n1,2,3,4,a,b\n");
  CsvReader csv(path);
  EXPECT_EQ(csv.FindColumn("y"), 2);  // The columns named twice but not read are no concern.
  const std::string message = ErrorOf([&] { csv.FindColumn("x"); });
  EXPECT_NE(message.find("column 'x' appears twice in the header (fields 2 and 4)"), std::string::npos) << message;
}

TEST(CsvTest, UnparsableNumberNamesFileLineColumnAndValue) {
  const std::string path = WriteFile("bad_number.csv", "time,x\n1,2\n2,abc\n");
  CsvReader csv(path);
  ASSERT_TRUE(csv.NextRow());
  ASSERT_TRUE(csv.NextRow());
  const std::string message = ErrorOf([&] { csv.Number(1); });
  EXPECT_NE(message.find(path + ":3: column 'x': cannot read 'abc' as a number"), std::string::npos) << message;
}

TEST(CsvTest, MissingFileNamesThePath) {
  const std::string path = std::string(RECKON_TEST_TMP) + "/csv_does_not_exist.csv";
  const std::string message = ErrorOf([&] { CsvReader csv(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("cannot open"), std::string::npos) << message;
}

TEST(CsvTest, EmptyFileAndCommentOnlyFileAreErrors) {
  const std::string empty = WriteFile("empty.csv", "");
  EXPECT_NE(ErrorOf([&] { CsvReader csv(empty); }).find("empty"), std::string::npos);
  const std::string comments = WriteFile("comments.csv", "# only\n\n# comments\n");
  EXPECT_NE(ErrorOf([&] { CsvReader csv(comments); }).find("no header"), std::string::npos);
}

TEST(CsvTest, MissingColumnListsTheColumnsFound) {
  const std::string path = WriteFile("missing_column.csv", "time,a,b\n1,2,3\n");
  CsvReader csv(path);
  const std::string message = ErrorOf([&] { csv.RequireColumn("x"); });
  EXPECT_NE(message.find("no column 'x'"), std::string::npos) << message;
  EXPECT_NE(message.find("'time', 'a', 'b'"), std::string::npos) << message;
}

TEST(CsvTest, ShortRowAndUnclosedQuoteAreErrorsWithTheLine) {
  const std::string path = WriteFile("short.csv", "time,x,y\n1,2\n\"3,4\n");
  CsvReader csv(path);
  ASSERT_TRUE(csv.NextRow());
  const std::string message = ErrorOf([&] { csv.Field(2); });
  EXPECT_NE(message.find(path + ":2:"), std::string::npos) << message;
  EXPECT_NE(message.find("'y'"), std::string::npos) << message;
  const std::string unclosed = ErrorOf([&] { csv.NextRow(); });
  EXPECT_NE(unclosed.find(path + ":3:"), std::string::npos) << unclosed;
  EXPECT_NE(unclosed.find("closing quote"), std::string::npos) << unclosed;
}

// Every row's line and fields, joined for comparison: "4:a|b|c".
std::vector<std::string> AllRows(const std::string& path, std::size_t block_bytes) {
  CsvReader csv(path, CsvDialect{}, block_bytes);
  std::vector<std::string> rows = {"header:" + csv.ColumnList()};
  while (csv.NextRow()) {
    std::string row = std::to_string(csv.line()) + ":";
    for (std::size_t i = 0; i < csv.size(); ++i) row += (i > 0 ? "|" : "") + std::string(csv.Field(i));
    rows.push_back(row);
  }
  return rows;
}

// A file with a byte order mark, CRLF and LF line ends, comments, blank lines, quoted fields and no final newline.
const char kMixedText[] =
    "\xEF\xBB\xBF# comment\r\n"
    "time,name,value\r\n"
    "1.5,\"a, b\",-2e3\r\n"
    "\r\n"
    "2.5,\"say \"\"hi\"\"\",+7\n"
    "# between\n"
    "3.5,,NaN";

TEST(CsvTest, EveryBlockSizeGivesTheSameRowsAndLines) {
  const std::string path = WriteFile("blocks.csv", kMixedText);
  const std::vector<std::string> whole = AllRows(path, CsvReader::kDefaultBlockBytes);  // Smaller than a block.
  ASSERT_EQ(whole.size(), 4u);
  EXPECT_EQ(whole[0], "header:'time', 'name', 'value'");
  EXPECT_EQ(whole[1], "3:1.5|a, b|-2e3");
  EXPECT_EQ(whole[2], "5:2.5|say \"hi\"|+7");
  EXPECT_EQ(whole[3], "7:3.5||NaN");  // The last line has no newline.
  // Blocks of 1 to 40 bytes put a boundary in every row, inside the byte order mark, between \r and \n, and
  // inside quotes; a line longer than the block grows the buffer.
  for (std::size_t block = 1; block <= 40; ++block) EXPECT_EQ(AllRows(path, block), whole) << "block " << block;
}

TEST(CsvTest, ARowStraddlingABlockBoundaryIsReadWhole) {
  // 16-byte blocks: the first ends between the \r and \n of line 2, the second inside "1,22,333" of line 3.
  const std::string path = WriteFile("straddle.csv", "time,x,y\r\n1,2,3\r\n1,22,333\r\n4,5,6\r\n");
  CsvReader csv(path, CsvDialect{}, 16);
  ASSERT_TRUE(csv.NextRow());
  ASSERT_TRUE(csv.NextRow());
  EXPECT_EQ(csv.line(), 3u);
  EXPECT_EQ(csv.Number(1), 22.0);
  EXPECT_EQ(csv.Number(2), 333.0);  // Without its \r.
  ASSERT_TRUE(csv.NextRow());
  EXPECT_EQ(csv.Number(0), 4.0);
  EXPECT_FALSE(csv.NextRow());
  EXPECT_EQ(csv.bytes(), 34u);
}

// Every row's line and fields as AllRows gives them, from runs of `pieces` pieces of `piece_bytes` each
// (CsvReader::TakeLines, CsvLineRows), after the header.
std::vector<std::string> AllRowsInPieces(const std::string& path, std::size_t block_bytes, std::size_t pieces,
                                         std::size_t piece_bytes) {
  CsvReader csv(path, CsvDialect{}, block_bytes);
  std::vector<std::string> rows = {"header:" + csv.ColumnList()};
  std::vector<CsvLines> lines;
  while (true) {
    csv.TakeLines(pieces, piece_bytes, &lines);
    if (lines.empty()) break;
    EXPECT_LE(lines.size(), pieces);
    for (const CsvLines& piece : lines) {
      EXPECT_TRUE(!piece.text.empty() && (piece.text.back() == '\n' || &piece == &lines.back()));
      CsvLineRows piece_rows(csv.row(), piece);
      while (piece_rows.NextRow()) {
        std::string row = std::to_string(piece_rows.line()) + ":";
        for (std::size_t i = 0; i < piece_rows.size(); ++i) {
          row += (i > 0 ? "|" : "") + std::string(piece_rows.Field(i));
        }
        rows.push_back(row);
      }
    }
  }
  return rows;
}

TEST(CsvTest, RunsOfLinesCutIntoPiecesGiveTheSameRowsAndLines) {
  const std::string path = WriteFile("pieces.csv", kMixedText);
  const std::vector<std::string> whole = AllRows(path, CsvReader::kDefaultBlockBytes);
  // Pieces of 1 to 40 bytes end at every line's end, runs of 1 to 3 pieces at every line's end too; blocks of 1
  // and 7 bytes make the buffer grow to a run while the run is gathered.
  for (std::size_t block : {std::size_t{1}, std::size_t{7}, CsvReader::kDefaultBlockBytes}) {
    for (std::size_t pieces = 1; pieces <= 3; ++pieces) {
      for (std::size_t piece_bytes = 1; piece_bytes <= 40; ++piece_bytes) {
        EXPECT_EQ(AllRowsInPieces(path, block, pieces, piece_bytes), whole)
            << "block " << block << ", " << pieces << " pieces of " << piece_bytes << " bytes";
      }
    }
  }
}

TEST(CsvTest, ErrorsInAPieceNameTheFileAndLineAsNextRowDoes) {
  const std::string path = WriteFile("piece_errors.csv", "time,x\r\n1,2\n# c\n\n2,abc\n3\n\"3,4\n5,\"6\"x\n");
  for (std::size_t piece_bytes : {std::size_t{1}, std::size_t{4}, std::size_t{1000}}) {
    CsvReader csv(path);
    std::vector<CsvLines> lines;
    csv.TakeLines(1, 1000, &lines);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_EQ(lines[0].first_line, 2u);
    CsvReader cut(path);
    cut.TakeLines(100, piece_bytes, &lines);
    std::vector<std::string> messages;
    for (const CsvLines& piece : lines) {
      CsvLineRows rows(cut.row(), piece);
      while (true) {
        const std::string error = ErrorOf([&] {
          if (!rows.NextRow()) throw InputError("end");
          rows.Number(1);
        });
        if (error == "end") break;
        if (!error.empty()) messages.push_back(error);
      }
    }
    ASSERT_EQ(messages.size(), 4u) << piece_bytes;
    EXPECT_EQ(messages[0], path + ":5: column 'x': cannot read 'abc' as a number; write a decimal number, or leave "
                                  "the field empty (or NaN) for missing");
    EXPECT_NE(messages[1].find(path + ":6: the row has 1 fields but column 'x' is field 2"), std::string::npos)
        << messages[1];
    EXPECT_NE(messages[2].find(path + ":7: a quoted field has no closing quote"), std::string::npos) << messages[2];
    EXPECT_NE(messages[3].find(path + ":8: unexpected text after a closing quote"), std::string::npos)
        << messages[3];
  }
}

TEST(CsvTest, ErrorsNameTheSameLineWithTinyBlocks) {
  const std::string path = WriteFile("tiny_errors.csv", "time,x\n1,2\n# c\n2,abc\n\"3,4\n");
  for (std::size_t block : {std::size_t{1}, std::size_t{3}, std::size_t{7}, CsvReader::kDefaultBlockBytes}) {
    CsvReader csv(path, CsvDialect{}, block);
    ASSERT_TRUE(csv.NextRow());
    ASSERT_TRUE(csv.NextRow());
    const std::string message = ErrorOf([&] { csv.Number(1); });
    EXPECT_NE(message.find(path + ":4: column 'x': cannot read 'abc' as a number"), std::string::npos) << message;
    const std::string unclosed = ErrorOf([&] { csv.NextRow(); });
    EXPECT_NE(unclosed.find(path + ":5:"), std::string::npos) << unclosed;
  }
  const std::string bom_only = WriteFile("bom_only.csv", "\xEF\xBB\xBF");
  for (std::size_t block = 1; block <= 4; ++block) {
    EXPECT_NE(ErrorOf([&] { CsvReader csv(bom_only, CsvDialect{}, block); }).find("empty"), std::string::npos);
  }
}

}  // namespace
}  // namespace reckon
