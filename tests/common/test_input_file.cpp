// The input-file layer itself: one error format, every problem at once, unknown and
// duplicate keys, quoted numbers, a second document, JSON positions, bounded reading.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <utility>

#include "steercal/common/enum_names.hpp"
#include "steercal/common/file_bytes.hpp"
#include "steercal/common/json_input.hpp"
#include "steercal/common/yaml_input.hpp"

namespace steercal {
namespace {

class TestFileError : public InputFileError {
 public:
  TestFileError(std::string file, std::vector<std::string> problems)
      : InputFileError("test", std::move(file), std::move(problems)) {}
};

enum class Colour { Red, Green };
constexpr EnumNames<Colour, 2> kColourNames{{{"red", Colour::Red}, {"green", Colour::Green}}};

struct Read {
  double speed = 0.0;
  std::vector<double> list;
  bool flag = false;
  std::optional<Colour> colour;
};

/// Reads a small YAML file of every kind of field; returns the problem lines.
std::vector<std::string> yamlProblems(const std::string& text, Read& read) {
  InputProblems problems("t.yaml");
  YamlReader reader(problems);
  if (const auto root = reader.loadDocument(text); root && root->IsMap()) {
    YamlMap top(reader, *root, "", root->Mark());
    top.number("speed_kph", "km/h", read.speed);
    top.numbers("list", "m", read.list, 2, 0.5);
    top.boolean("flag", read.flag);
    read.colour = top.choice("colour", kColourNames);
    top.rejectUnknownKeys();
  }
  try {
    problems.throwIfAny<TestFileError>();
  } catch (const TestFileError& e) {
    const std::string head =
        "test file t.yaml: " + std::to_string(e.problems().size()) + " problem(s):\nt.yaml:";
    EXPECT_EQ(std::string(e.what()).substr(0, head.size()), head);
    return e.problems();
  }
  return {};
}

TEST(InputFile, YamlReadsEveryKindOfField) {
  Read read;
  EXPECT_TRUE(
      yamlProblems("speed_kph: 100\nlist: [1, 3]\nflag: true\ncolour: green\n", read).empty());
  EXPECT_EQ(read.speed, 100.0);
  EXPECT_EQ(read.list, (std::vector<double>{0.5, 1.5}));
  EXPECT_TRUE(read.flag);
  EXPECT_EQ(read.colour, Colour::Green);
}

TEST(InputFile, YamlReportsEveryProblemInFileOrder) {
  Read read;
  const auto problems = yamlProblems(
      "speed_kp: 100\nlist: [1, \"3\"]\nflag: \"true\"\ncolour: blue\nlist: [1, 2]\n", read);
  const std::vector<std::string> expected{
      "t.yaml:1:1: speed_kph: got nothing (key missing); expected a number in km/h",
      "t.yaml:1:1: speed_kp: got an unknown key; expected a key of the top level; did you mean "
      "speed_kph?",
      "t.yaml:2:11: list[1]: got \"3\"; expected a number in m",
      "t.yaml:3:7: flag: got \"true\"; expected true or false",
      "t.yaml:4:9: colour: got blue; expected red or green",
      "t.yaml:5:1: list: got a duplicate key; expected each key once"};
  EXPECT_EQ(problems, expected);
  EXPECT_FALSE(read.colour.has_value());
}

TEST(InputFile, YamlRefusesASecondDocumentAndReportsSyntax) {
  Read read;
  auto problems =
      yamlProblems("speed_kph: 1\nlist: [1, 2]\ncolour: red\n---\nspeed_kph: 2\n", read);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0],
            "t.yaml:5:1: document 2: got a second YAML document; expected one document per file");
  problems = yamlProblems("speed_kph: [1\n", read);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("YAML syntax"), std::string::npos) << problems[0];
}

// yaml-cpp 0.7's LoadAll never returned on these (fuzz/regressions/maneuver/).
TEST(InputFile, YamlRefusesACommaWhereNoValueCanStart) {
  Read read;
  for (const auto& [text, at] :
       {std::pair{",", "1:1"}, {"speed_kph: 1\n...\n,\n", "3:1"}, {"[1, 2],\n", "1:7"}}) {
    const auto problems = yamlProblems(text, read);
    ASSERT_EQ(problems.size(), 1u) << text;
    EXPECT_EQ(problems[0], std::string("t.yaml:") + at +
                               ": YAML syntax: got ',' where no value can start; expected "
                               "well-formed YAML");
  }
}

TEST(InputFile, JsonRecordsKeyPositionsDuplicatesAndUnknownKeys) {
  InputProblems problems("t.json");
  JsonReader reader(problems);
  const std::string text =
      "{\n  \"speed\": 1.5,\n  \"list\": [1, \"x\", 3],\n  \"colour\": \"blue\",\n"
      "  \"speed\": 2,\n  \"nested\": {\"a\\\"b\": true, \"count\": 1e999}\n}\n";
  EXPECT_FALSE(reader.parse(text).has_value());  // 1e999 overflows: a syntax problem
  ASSERT_EQ(problems.lines().size(), 2u);
  EXPECT_EQ(problems.lines()[0], "t.json:5:3: speed: got a duplicate key; expected each key once");
  EXPECT_NE(problems.lines()[1].find("t.json:6:"), std::string::npos) << problems.lines()[1];

  InputProblems second("t.json");
  JsonReader again(second);
  const auto root = again.parse(
      "{\n  \"speed\": 1.5,\n  \"list\": [1, \"x\", 3],\n  \"colour\": \"blue\",\n"
      "  \"nested\": {\"a\\\"b\": true, \"cont\": 7}\n}\n");
  ASSERT_TRUE(root.has_value());
  JsonObject doc(again, &*root, "");
  EXPECT_EQ(doc.number("speed"), 1.5);
  EXPECT_FALSE(doc.numbers("list", 3, "three numbers").has_value());
  EXPECT_FALSE(doc.choice("colour", kColourNames).has_value());
  JsonObject nested = doc.object("nested");
  EXPECT_EQ(nested.boolean("a\"b"), true);
  EXPECT_FALSE(nested.integer("count", 0, 10).has_value());
  nested.rejectUnknownKeys();
  doc.rejectUnknownKeys();
  const std::vector<std::string> expected{
      "t.json:3:15: list[1]: got \"x\"; expected a finite number",
      "t.json:4:3: colour: got \"blue\"; expected one of 'red', 'green'",
      "t.json:5:3: nested.count: got nothing (key missing); expected a whole number from 0 to 10",
      "t.json:5:28: nested.cont: got an unknown key; expected a key of nested; did you mean "
      "count?"};
  EXPECT_EQ(second.lines(), expected);
}

TEST(InputFile, EnumTablesServeNamesValuesAndRules) {
  EXPECT_EQ(enumName(kColourNames, Colour::Green), "green");
  EXPECT_EQ(enumValue(kColourNames, "red"), Colour::Red);
  EXPECT_FALSE(enumValue(kColourNames, "Red").has_value());
  EXPECT_EQ(enumChoices(kColourNames), "red or green");
  EXPECT_EQ(orList({"a", "b", "c"}), "a, b or c");
  EXPECT_EQ(enumNameMap(kColourNames).at("green"), Colour::Green);
}

TEST(InputFile, ReadFileBytesIsBoundedAndNamesThePath) {
  const auto path =
      std::filesystem::temp_directory_path() / ("steercal_bytes_" + std::to_string(::getpid()));
  std::ofstream(path) << "0123456789";
  EXPECT_EQ(readFileBytes(path), "0123456789");
  try {
    readFileBytes(path, 9);
    ADD_FAILURE() << "read a file above the limit";
  } catch (const FileReadError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ": 10 bytes, more than the 9"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
  try {
    readFileBytes(path);
    ADD_FAILURE() << "read a missing file";
  } catch (const FileReadError& e) {
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(readFileBytes(std::filesystem::temp_directory_path()), FileReadError);
}

}  // namespace
}  // namespace steercal
