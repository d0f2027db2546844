// The one strict YAML reader: its rules for size, documents, keys and
// numbers, and the message format every input file kind shares.
#include "common/yaml_reader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <limits>
#include <string>

namespace hoptune::common {
namespace {

// The message of the InputError that `f` throws ("" if it throws none).
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

YamlMap top(const std::string& text) { return YamlMap(parseYamlMap(text, "f.yaml"), "f.yaml"); }

// Found by fuzz_scenario: yaml-cpp 0.7's LoadAll reads a stray ',' as an
// endless run of empty documents and allocated about 250 MB/s until killed.
TEST(common_yaml_reader, AStrayCommaIsRefusedAtOnce) {
  for (const char* text : {",", ",a", "]", "}"}) {
    const std::string msg = errorOf([&] { parseYamlMap(text, "f.yaml"); });
    EXPECT_EQ(msg.rfind("f.yaml: ", 0), 0u) << text << ": " << msg;
  }
  EXPECT_EQ(errorOf([] { parseYamlMap(",", "f.yaml"); }),
            "f.yaml: not valid YAML: a stray ',', ']' or '}' at the top level");
  EXPECT_NE(errorOf([] { parseYamlMap("a: 1\n---\nb: 2\n---\nc: 3\n", "f.yaml"); })
                .find("holds 3 or more YAML documents"),
            std::string::npos);
}

TEST(common_yaml_reader, BoundTextWritesNoBoundAsInf) {
  EXPECT_EQ(boundText(kNoBound), "inf");
  EXPECT_EQ(boundText(-kNoBound), "-inf");
  EXPECT_EQ(boundText(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(boundText(0.1), "0.1");
  EXPECT_EQ(boundText(-2.5e-7), "-2.5e-07");
}

TEST(common_yaml_reader, ReadsNumbersInOneGrammar) {
  YamlMap m = top("a: 0.25\nb: -1.0e-05\nc: inf\nd: 3\n");
  EXPECT_EQ(m.number("a", 0, 0, 1), 0.25);
  EXPECT_EQ(m.number("b", 0, -1, 1), -1e-5);
  EXPECT_EQ(m.number("c", 0, 0, 1e300), 1e300);  // "no bound"
  EXPECT_EQ(m.integer("d", 0, 0, 10), 3);
  m.finish();
}

TEST(common_yaml_reader, RefusesWhatIsNotAPlainNumber) {
  for (const std::string bad : {"'0.1'", "\"0.1\"", "0x10", "+-0.1", "1,5", "nan", ".nan", "1e",
                                "!!float 1", "[1]", "{v: 1}", "one"}) {
    const std::string e = errorOf([&] { top("k: " + bad + "\n").number("k", 0, -10, 10); });
    EXPECT_NE(e.find("f.yaml: key 'k' "), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("[-10, 10]"), std::string::npos) << bad << ": " << e;
  }
}

TEST(common_yaml_reader, NamesFileKeyValueAndRange) {
  YamlMap m = top("stability:\n  accuracy: 0.5\n");
  YamlMap st = m.map("stability");
  EXPECT_EQ(errorOf([&] { st.number("accuracy", 1e-9, 1e-12, 1e-6); }),
            "f.yaml: key 'stability.accuracy' = 0.5 is outside the valid range [1e-12, 1e-06]");
  EXPECT_EQ(errorOf([&] { st.number("settle", 0, 1, 200, true); }),
            "f.yaml: key 'stability.settle' is missing (valid range [1, 200])");
  EXPECT_EQ(errorOf([&] { top("n: 2.5\n").integer("n", 0, 0, 10); }),
            "f.yaml: key 'n' = 2.5 must be an integer");
  EXPECT_EQ(errorOf([&] { top("m: simplex\n").choice("m", "a", {"a", "b"}); }),
            "f.yaml: key 'm' = 'simplex' is not one of: a, b");
}

TEST(common_yaml_reader, RefusesUnknownDuplicateAndNonStringKeys) {
  EXPECT_EQ(errorOf([&] {
              YamlMap m = top("a: 1\nb: 2\n");
              m.number("a", 0, 0, 9);
              m.finish();
            }),
            "f.yaml: key 'b' is unknown (valid keys: a)");
  EXPECT_EQ(errorOf([&] { top("a: 1\nb: 2\na: 3\n"); }),
            "f.yaml: key 'a' is given twice (again at line 3)");
  EXPECT_NE(errorOf([&] { top("[1, 2]: 3\n"); }).find("not a plain string"), std::string::npos);
  EXPECT_NE(errorOf([&] { top("'a': 3\n"); }).find("line 1 that is not a plain string"),
            std::string::npos);
  EXPECT_EQ(errorOf([&] { top("s: 3\n").map("s"); }), "f.yaml: key 's' must be a map");
}

TEST(common_yaml_reader, RefusesSeveralDocumentsBadYamlAndAListAtTheTop) {
  EXPECT_NE(errorOf([] { parseYamlMap("a: 1\n---\nb: 2\n", "f.yaml"); }).find("2 YAML documents"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseYamlMap("a: [1\n", "f.yaml"); }).find("f.yaml: not valid YAML"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseYamlMap("- 1\n- 2\n", "f.yaml"); }).find("must be a YAML map"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseYamlMap("", "f.yaml"); }).find("must be a YAML map"),
            std::string::npos);
}

TEST(common_yaml_reader, ReadsOnlyBoundedRegularFiles) {
  const std::string path = ::testing::TempDir() + "hoptune_yaml_" + std::to_string(::getpid());
  {
    std::ofstream out(path);
    out << "a: 1\n";
  }
  EXPECT_EQ(readInputFile(path), "a: 1\n");
  EXPECT_NE(errorOf([&] { readInputFile(path, 3); }).find("above the limit of 3 bytes"),
            std::string::npos);
  EXPECT_EQ(errorOf([] { readInputFile("/dev/zero"); }), "/dev/zero: is not a regular file");
  EXPECT_EQ(errorOf([] { readInputFile("/nonexistent/x.yaml"); }),
            "/nonexistent/x.yaml: cannot open the file");
  EXPECT_NE(errorOf([] { parseYamlMap(std::string(kMaxInputFileBytes + 1, ' '), "big.yaml"); })
                .find("big.yaml: is 1048577 bytes"),
            std::string::npos);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace hoptune::common
