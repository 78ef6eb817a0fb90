// Protocol-file and command-line readers of topology constraints.
#include "loft/io/topology_protocol.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

#include "io_test_util.hpp"

namespace {
loft::TopologyConstraints protocol_of(const std::string& text, int n = -1) {
  std::istringstream in(text);
  return loft::parse_topology_protocol(in, "p.txt", n);
}
// where() of the IoError thrown for `text`, or "" if none is thrown
std::string protocol_error_where(const std::string& text, int n = -1) {
  try {
    protocol_of(text, n);
  } catch (const loft::IoError& e) {
    return e.where();
  }
  return "";
}
std::string constraint_error(const std::string& text) {
  try {
    loft::parse_label_constraint(text);
  } catch (const loft::InvalidInput& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("protocol: mug.txt and liver.txt first blocks", "[io][protocol]") {
  const auto mug = protocol_of("-1 1\n-1\n1\n#\n", 2);
  CHECK(mug.num_labels == 2);
  REQUIRE(mug.labels.size() == 1);
  CHECK(mug.labels[0].label == 1);
  CHECK(mug.labels[0].genera == std::vector<int>{1});
  CHECK(mug.find(0) == nullptr);
  // liver block 1, followed by other blocks that must be ignored (one is malformed)
  const std::string liver =
      "1 -1 1 2 1 1\n0\n-1\n0\n0 0\n-1\n-1\n#\n\n-1 -1 -1 -1 -1 -1\n-1\n-1\n#\nnot a block\n";
  const auto lv = protocol_of(liver, 6);
  CHECK(lv.num_labels == 6);
  REQUIRE(lv.labels.size() == 5);
  CHECK(lv.labels[0].label == 0);
  CHECK(lv.labels[0].genera == std::vector<int>{0});
  CHECK(lv.find(1) == nullptr);
  CHECK(lv.find(2)->genera == std::vector<int>{0});
  CHECK(lv.find(4)->genera == std::vector<int>{-1});
  CHECK(lv.find(3)->genera == std::vector<int>{0, 0});
  CHECK(lv.find(3)->components() == 2);
  CHECK(lv.find(5)->genera == std::vector<int>{-1});
  // no '#' at all, blank lines and CRLF are fine; genera are sorted (a multiset)
  const auto b = protocol_of("\n2 -1\r\n\n 3 -1\r\n-1\n", 2);
  CHECK(b.find(0)->genera == std::vector<int>{-1, 3});
  // file reader
  const auto path = write_text("liver_protocol.txt", liver);
  CHECK(loft::read_topology_protocol(path, 6).labels.size() == 5);
  CHECK_THROWS_AS(loft::read_topology_protocol(path + ".missing"), loft::IoError);
}

TEST_CASE("protocol: malformed files name the line", "[io][protocol]") {
  // label count mismatch: line 1 (after a blank line: line 2)
  CHECK(protocol_error_where("-1 1\n-1\n1\n", 3) == "p.txt:1");
  CHECK(protocol_error_where("\n-1 1\n-1\n1\n", 1) == "p.txt:2");
  CHECK(protocol_error_where("-1 x\n-1\n1\n") == "p.txt:1");
  CHECK(protocol_error_where("-1 0\n-1\n\n") == "p.txt:1");      // count 0
  CHECK(protocol_error_where("-1 -2\n-1\n-1\n") == "p.txt:1");   // count below -1
  CHECK(protocol_error_where("-1 2\n-1\n1\n#\n") == "p.txt:3");  // one genus for a count of 2
  CHECK(protocol_error_where("-1 1\n0\n1\n") == "p.txt:2");      // free label line not -1
  CHECK(protocol_error_where("-1 1\n-1\n1.5\n") == "p.txt:3");
  CHECK(protocol_error_where("-1 1\n-1\n-3\n") == "p.txt:3");
  CHECK(protocol_error_where("-1 1\n-1\n#\n1\n") == "p.txt:3");  // block ends early
  CHECK(protocol_error_where("-1 1\n-1\n1\n0\n") == "p.txt:4");  // extra line
  CHECK(protocol_error_where("#\n-1 1\n") == "p.txt:1");         // empty first block
  CHECK(protocol_error_where("") == "p.txt:1");
  CHECK(protocol_error_where("-1 1\n-1\n1\n", 2).empty());
}

TEST_CASE("constraint argument: the command-line form", "[io][protocol]") {
  const auto a = loft::parse_label_constraint("2=0,0");
  CHECK(a.label == 2);
  CHECK(a.genera == std::vector<int>{0, 0});
  const auto b = loft::parse_label_constraint("4=-1");
  CHECK(b.label == 4);
  CHECK(b.genera == std::vector<int>{-1});
  const auto f = loft::parse_label_constraint("3=free");
  CHECK(f.free());
  CHECK(f.label == 3);
  CHECK(a.to_string() == "2=0,0");
  CHECK(f.to_string() == "3=free");
  // errors name the text and the field
  CHECK(constraint_error("2").find("constraint '2'") == 0);
  CHECK(constraint_error("x=1").find("label 'x'") != std::string::npos);
  CHECK(constraint_error("-1=1").find("label '-1'") != std::string::npos);
  CHECK(constraint_error("2=").find("no genus") != std::string::npos);
  CHECK(constraint_error("2=0,,1").find("entry 2") != std::string::npos);
  CHECK(constraint_error("2=0,a").find("entry 2 'a'") != std::string::npos);
  CHECK(constraint_error("2=0,-2").find("entry 2 is -2") != std::string::npos);
  CHECK(constraint_error("2=1 ").find("entry 1") != std::string::npos);
  // set(): replace, remove by a free constraint, keep labels ascending
  loft::TopologyConstraints tc;
  tc.set(loft::parse_label_constraint("4=-1"));
  tc.set(loft::parse_label_constraint("2=1,0"));
  REQUIRE(tc.labels.size() == 2);
  CHECK(tc.labels[0].label == 2);
  CHECK(tc.labels[0].genera == std::vector<int>{0, 1});
  tc.set(loft::parse_label_constraint("2=3"));
  CHECK(tc.find(2)->genera == std::vector<int>{3});
  tc.set(loft::parse_label_constraint("2=free"));
  CHECK(tc.find(2) == nullptr);
  CHECK(tc.labels.size() == 1);
  CHECK_THROWS_AS(tc.set(loft::LabelConstraint{1, {-2}}), loft::InvalidInput);
}

namespace {
// protocol_of for expect_read_error, for data with `n` labels (-1: not known)
auto read_protocol_of_labels(int n) {
  return [n](const std::string& text) { protocol_of(text, n); };
}
const auto read_protocol = read_protocol_of_labels(-1);
}  // namespace

// docs/formats.md, "What each reader accepts and rejects": one check per row of the topology
// protocol table.
TEST_CASE("protocol: the docs/formats.md table, row by row", "[io][protocol][formats]") {
  // blank lines, any whitespace, CRLF; only the first block
  const auto a = protocol_of("\r\n  1\t-1 2 \r\n\r\n0\r\n-1\r\n 0  -1\r\n# next\r\n9 9\r\n", 3);
  CHECK(a.num_labels == 3);
  REQUIRE(a.labels.size() == 2);
  CHECK(a.labels[0].label == 0);
  CHECK(a.labels[0].genera == std::vector<int>{0});
  CHECK(a.labels[1].label == 2);
  CHECK(a.labels[1].genera == std::vector<int>{-1, 0});  // ascending; -1 = any genus
  CHECK(a.find(1) == nullptr);                           // free
  // rejected, with the message of the table
  expect_read_error(read_protocol, "", "p.txt:1: empty protocol: no label counts");
  expect_read_error(read_protocol, "# only\n1\n0\n", "empty protocol");
  expect_read_error(read_protocol, "1 x\n0\n0\n",
                    "p.txt:1: expected an integer component count (entry 2), found 'x'");
  expect_read_error(read_protocol, "1\n0.5\n",
                    "p.txt:2: expected an integer genus (entry 1), found '0.5'");
  expect_read_error(read_protocol, "-1 0\n-1\n1\n",
                    "p.txt:1: label 1: component count 0 (>= 1, or -1 = free)");
  expect_read_error(read_protocol, "-2\n-1\n", "label 0: component count -2");
  expect_read_error(read_protocol, "1\n-2\n",
                    "p.txt:2: label 0: genus -2 (entry 1) is below -1 (-1 = any genus)");
  expect_read_error(read_protocol_of_labels(3), "1 1\n0\n0\n",
                    "p.txt:1: the label counts line has 2 entries but the data has 3 labels");
  expect_read_error(read_protocol, "1 1\n0\n",
                    "p.txt:2: the block ends before the genus line of label 1");
  expect_read_error(read_protocol, "2\n0\n", "p.txt:2: label 0: 1 genus entries for a count of 2");
  expect_read_error(read_protocol, "1\n0\n0\n", "p.txt:3: extra line after the 1 label lines");
  expect_read_error(read_protocol, "-1\n0\n",
                    "p.txt:2: label 0: free (count -1 on line 1), so its line must be a single -1");
  // a hostile count (2^31 - 1 surfaces) allocates nothing: the genus line is compared with it
  expect_read_error(read_protocol, "2147483647\n0\n", "1 genus entries for a count of 2147483647");
  expect_read_error(read_protocol, "2147483648\n0\n", "expected an integer component count");
}
