// The writer's promises (issue 2, "Writer"), checked on one parsed document:
//   parse -> write -> parse gives an equal document;
//   writing the re-parsed document again gives identical bytes;
//   text -> binary -> text gives an equal document (and the same bytes).
// Shared by the tests over data/ and over the real exporter files.
#pragma once

#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <string>
#include <string_view>

namespace aam::testing {

/// Reads `bytes` (named `what` in failure messages) and fails the current
/// test unless it parses with no diagnostic at all.
inline void expect_clean_read(std::string_view bytes, const std::string& what, Document* out) {
  ReadResult r = read_memory(bytes, ReadOptions{what, false});
  ASSERT_TRUE(r.ok()) << what << ": " << (r.error() ? r.error()->format() : std::string("no error?"));
  EXPECT_TRUE(r.diagnostics.empty()) << what << ": first diagnostic: " << r.diagnostics.front().format();
  *out = std::move(*r.document);
}

/// Checks every round-trip promise on `doc` (a document read from a file).
inline void expect_round_trips(const Document& doc) {
  // parse -> write -> parse
  const std::string text = write_string(doc);
  ASSERT_FALSE(text.empty());
  Document reparsed;
  ASSERT_NO_FATAL_FAILURE(expect_clean_read(text, "<text output>", &reparsed));
  EXPECT_EQ(first_difference(doc, reparsed), "");
  EXPECT_TRUE(doc == reparsed);
  EXPECT_EQ(reparsed.encoding, Encoding::Text);
  EXPECT_EQ(reparsed.line_end, LineEnd::CrLf) << "the writer writes CR LF by default";

  // a writer's output comes back byte for byte
  EXPECT_TRUE(write_string(reparsed) == text) << "writing the re-parsed document changed its bytes";

  // text -> binary -> text
  WriteOptions binary;
  binary.encoding = Encoding::Binary;
  const std::string bin = write_string(reparsed, binary);
  ASSERT_GE(bin.size(), 7u);
  EXPECT_EQ(bin.substr(0, 7), "BINARY\n");
  Document from_binary;
  ASSERT_NO_FATAL_FAILURE(expect_clean_read(bin, "<binary output>", &from_binary));
  EXPECT_EQ(from_binary.encoding, Encoding::Binary);
  EXPECT_EQ(first_difference(doc, from_binary), "");
  EXPECT_TRUE(write_string(from_binary) == text) << "text -> binary -> text changed the text";
  EXPECT_TRUE(write_string(from_binary, binary) == bin) << "binary output is not stable";

  // LF on request reads back to the same document
  WriteOptions lf;
  lf.line_end = LineEnd::Lf;
  const std::string text_lf = write_string(doc, lf);
  EXPECT_EQ(text_lf.find('\r'), std::string::npos);
  Document from_lf;
  ASSERT_NO_FATAL_FAILURE(expect_clean_read(text_lf, "<LF output>", &from_lf));
  EXPECT_EQ(from_lf.line_end, LineEnd::Lf);
  EXPECT_EQ(first_difference(doc, from_lf), "");
}

} // namespace aam::testing
