#include "cellmatrix/core/validate.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace cellmatrix {
namespace {

constexpr char kFile[] = "net.toml";

toml::table parse(std::string_view text) {
  return toml::parse(text, std::string_view(kFile));
}

// Designated initializers would be shorter, but GCC 12 -Wextra flags every omitted member.
ParamSpec param(std::string key, ParamType type, std::string default_toml,
                std::optional<double> min = std::nullopt,
                std::optional<double> max = std::nullopt) {
  ParamSpec spec;
  spec.key = std::move(key);
  spec.type = type;
  spec.default_toml = std::move(default_toml);
  spec.min = min;
  spec.max = max;
  return spec;
}

// One parameter of every type, so that each test only writes the keys it is about.
ObjectSpec test_spec() {
  ObjectSpec spec;
  spec.type = "test";
  spec.doc = "object with one parameter of every type";
  spec.params = {
      param("temperature", ParamType::kReal, "10.0", 0.0),
      param("steps", ParamType::kInteger, "", 1.0, 1000.0),
      param("periodic", ParamType::kBoolean, "true"),
      param("image", ParamType::kString, "\"\""),
      param("neighbourhood", ParamType::kChoice, "\"moore\""),
      param("position", ParamType::kRealArray, "[0, 0]", 0.0, 100.0),
      param("target_area", ParamType::kRealPerKind, "50", 0.0),
      param("adhesion", ParamType::kKindPairTable, "{}", -100.0, 100.0),
      param("drift", ParamType::kReal, "0.0", std::nullopt, 1.0),
      param("steps_total", ParamType::kInteger, "0", 0.0),
  };
  spec.params[4].choices = {"moore", "von_neumann"};
  return spec;
}

InputError expect_input_error(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return InputError("", 0, "", "");
}

// Validates the body of a [cpm] table (which starts on line 2 of the document).
ParamValues validate_cpm(const std::string& body) {
  const toml::table root = parse("# test scenario\n[cpm]\n" + body);
  return validate_object(*root["cpm"].as_table(), test_spec(), kFile, "cpm");
}

InputError cpm_error(const std::string& body) {
  return expect_input_error([&] { validate_cpm(body); });
}

TEST(ParamTypeName, NamesEveryType) {
  EXPECT_STREQ(param_type_name(ParamType::kReal), "real");
  EXPECT_STREQ(param_type_name(ParamType::kInteger), "integer");
  EXPECT_STREQ(param_type_name(ParamType::kBoolean), "boolean");
  EXPECT_STREQ(param_type_name(ParamType::kString), "string");
  EXPECT_STREQ(param_type_name(ParamType::kChoice), "choice");
  EXPECT_STREQ(param_type_name(ParamType::kRealArray), "real array");
  EXPECT_STREQ(param_type_name(ParamType::kRealPerKind), "real per kind");
  EXPECT_STREQ(param_type_name(ParamType::kKindPairTable), "kind-pair table");
}

TEST(ValidateObject, FillsDefaults) {
  const ParamValues values = validate_cpm("steps = 5\n");
  EXPECT_EQ(values.integer("steps"), 5);
  EXPECT_DOUBLE_EQ(values.real("temperature"), 10.0);
  EXPECT_TRUE(values.boolean("periodic"));
  EXPECT_EQ(values.text("image"), "");
  EXPECT_EQ(values.text("neighbourhood"), "moore");
  EXPECT_EQ(values.reals("position"), (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(values.per_kind("target_area"), (std::map<std::string, double>{{"*", 50.0}}));
  EXPECT_TRUE(values.kind_pairs("adhesion").empty());
  EXPECT_TRUE(values.has("temperature"));
  EXPECT_EQ(values.file(), kFile);
  EXPECT_EQ(values.path(), "cpm");
}

TEST(ValidateObject, AcceptsEveryTypeWhenGiven) {
  const ParamValues values = validate_cpm(
      "temperature = 3\n"  // a TOML integer is a fine real
      "steps = 1000\n"
      "periodic = false\n"
      "image = \"cells.png\"\n"
      "neighbourhood = \"von_neumann\"\n"
      "position = [1.5, 100]\n"
      "target_area = 0\n"
      "adhesion = {\"cell:medium\" = -100, \"cell:cell\" = 100}\n"
      "drift = -1e9\n");
  EXPECT_DOUBLE_EQ(values.real("temperature"), 3.0);
  EXPECT_EQ(values.integer("steps"), 1000);
  EXPECT_FALSE(values.boolean("periodic"));
  EXPECT_EQ(values.text("image"), "cells.png");
  EXPECT_EQ(values.text("neighbourhood"), "von_neumann");
  EXPECT_EQ(values.reals("position"), (std::vector<double>{1.5, 100.0}));
  EXPECT_DOUBLE_EQ(values.real("drift"), -1e9);
}

TEST(ValidateObject, UnknownKeyWithSuggestion) {
  const InputError e = cpm_error("steps = 5\ntemprature = 3\n");
  EXPECT_STREQ(e.what(), "unknown key 'cpm.temprature' (did you mean 'cpm.temperature'?)");
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "cpm.temprature");
  EXPECT_EQ(e.located_message(),
            "net.toml:4: unknown key 'cpm.temprature' (did you mean 'cpm.temperature'?)");
}

TEST(ValidateObject, UnknownKeyWithoutSuggestion) {
  const InputError e = cpm_error("steps = 5\ncolour = 3\n");
  EXPECT_STREQ(e.what(), "unknown key 'cpm.colour'");
  EXPECT_EQ(e.line(), 4);
}

TEST(ValidateObject, EmptyPathPrintsBareKey) {
  const toml::table root = parse("steps = 5\ntemprature = 3\n");
  const InputError e = expect_input_error([&] { validate_object(root, test_spec(), kFile, ""); });
  EXPECT_STREQ(e.what(), "unknown key 'temprature' (did you mean 'temperature'?)");
  EXPECT_EQ(e.line(), 2);
}

TEST(ValidateObject, IgnoredKeysAreAllowedAndKept) {
  const ParamValues values = validate_cpm("type = \"metropolis\"\nsteps = 5\n");
  EXPECT_TRUE(values.has("type"));
  EXPECT_EQ(values.text("type"), "metropolis");

  const toml::table root = parse("[cpm]\nsteps = 5\nkind = \"x\"\n");
  EXPECT_NO_THROW(validate_object(*root["cpm"].as_table(), test_spec(), kFile, "cpm", {"kind"}));
  EXPECT_THROW(validate_object(*root["cpm"].as_table(), test_spec(), kFile, "cpm", {}), InputError);
}

TEST(ValidateObject, ReportsTheFirstProblemInFileOrder) {
  // toml::table iterates alphabetically; the user should still see line 3 before line 4.
  const InputError e = cpm_error("steps = 5\nzzz = 1\naaa = 2\n");
  EXPECT_STREQ(e.what(), "unknown key 'cpm.zzz'");
  EXPECT_EQ(e.line(), 4);
}

TEST(ValidateObject, WrongTypeForEveryParamType) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"temperature = \"hot\"", "'cpm.temperature' must be a real number (got string)"},
      {"steps = 2.5", "'cpm.steps' must be an integer (got float)"},
      {"periodic = 1", "'cpm.periodic' must be a boolean (got integer)"},
      {"image = 3", "'cpm.image' must be a string (got integer)"},
      {"neighbourhood = 4",
       "'cpm.neighbourhood' must be one of \"moore\", \"von_neumann\" (got integer)"},
      {"position = 3", "'cpm.position' must be an array of real numbers (got integer)"},
      {"position = [1, \"a\"]", "'cpm.position[1]' must be a real number (got string)"},
      {"target_area = \"big\"",
       "'cpm.target_area' must be a real number or a table of real numbers per kind (got "
       "string)"},
      {"target_area = {cell = true}", "'cpm.target_area.cell' must be a real number (got boolean)"},
      {"adhesion = [1]",
       "'cpm.adhesion' must be a table of real numbers per kind pair, like {\"a:b\" = 1.0} (got "
       "array)"},
      {"adhesion = {\"a:b\" = \"x\"}", "'cpm.adhesion.a:b' must be a real number (got string)"},
      {"adhesion = {cellmedium = 1}",
       "'cpm.adhesion': key \"cellmedium\" is not a kind pair (expected \"kind:kind\")"},
      {"adhesion = {\"a:b:c\" = 1}",
       "'cpm.adhesion': key \"a:b:c\" is not a kind pair (expected \"kind:kind\")"},
      {"adhesion = {\":b\" = 1}",
       "'cpm.adhesion': key \":b\" is not a kind pair (expected \"kind:kind\")"},
      {"temperature = 1979-05-27", "'cpm.temperature' must be a real number (got date)"},
  };
  for (const auto& [line, message] : cases) {
    SCOPED_TRACE(line);
    const InputError e = cpm_error(line + "\n" + (line.starts_with("steps") ? "" : "steps = 5\n"));
    EXPECT_EQ(e.what(), message);
    EXPECT_EQ(e.file(), kFile);
    EXPECT_EQ(e.line(), 3);
  }
}

TEST(ValidateObject, OutOfRange) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"steps = 0", "'cpm.steps' = 0 is out of range [1, 1000]"},
      {"steps = 1001", "'cpm.steps' = 1001 is out of range [1, 1000]"},
      {"temperature = -0.5", "'cpm.temperature' = -0.5 is out of range [0, inf]"},
      {"temperature = nan", "'cpm.temperature' = nan is not a finite number"},
      {"temperature = inf", "'cpm.temperature' = inf is not a finite number"},
      {"drift = -inf", "'cpm.drift' = -inf is not a finite number"},
      // An integer without a stated maximum is a 32-bit count (2³² used to wrap to 0).
      {"steps_total = 4294967296",
       "'cpm.steps_total' = 4294967296 is out of range [0, 2147483647]"},
      {"drift = 7", "'cpm.drift' = 7 is out of range [-inf, 1]"},
      {"position = [1, 200]", "'cpm.position[1]' = 200 is out of range [0, 100]"},
      {"target_area = -1", "'cpm.target_area' = -1 is out of range [0, inf]"},
      {"target_area = {cell = 1, wall = -2.5}",
       "'cpm.target_area.wall' = -2.5 is out of range [0, inf]"},
      {"adhesion = {\"a:b\" = 1e3}", "'cpm.adhesion.a:b' = 1000 is out of range [-100, 100]"},
  };
  for (const auto& [line, message] : cases) {
    SCOPED_TRACE(line);
    const InputError e = cpm_error(line + "\n" + (line.starts_with("steps") ? "" : "steps = 5\n"));
    EXPECT_EQ(e.what(), message);
    EXPECT_EQ(e.line(), 3);
  }
}

// A message quoting the input stays one line without terminal escapes (the mutation fuzzer
// found the TOML parser quoting a U+2028 line separator).
TEST(InputErrorMessage, ControlCharactersAndLineSeparatorsAreEscaped) {
  const InputError e("f.toml", 3, "", "saw '\u2028', '\x1b[31m', '\n' and 'µ'");
  EXPECT_EQ(e.located_message(), "f.toml:3: saw '\\u2028', '\\x1b[31m', '\\x0a' and 'µ'");
}

TEST(ValidateObject, BoundsAreInclusive) {
  EXPECT_NO_THROW(validate_cpm("steps = 1\ntemperature = 0\nposition = [0, 100]\n"));
  EXPECT_NO_THROW(validate_cpm("steps = 1000\nadhesion = {\"a:b\" = -100.0}\n"));
}

TEST(ValidateObject, MissingRequiredKeyIsReportedAtTheTable) {
  const InputError e = cpm_error("temperature = 1\n");
  EXPECT_STREQ(e.what(), "missing required key 'cpm.steps'");
  EXPECT_EQ(e.line(), 2);  // the [cpm] header
  EXPECT_EQ(e.key(), "cpm.steps");
}

TEST(ValidateObject, MissingRequiredKeyInArrayOfTables) {
  const toml::table root = parse("[[init]]\nsteps = 1\n\n[[init]]\ntemperature = 2\n");
  const toml::table& second = *root["init"][1].as_table();
  const InputError e =
      expect_input_error([&] { validate_object(second, test_spec(), kFile, "init.1"); });
  EXPECT_STREQ(e.what(), "missing required key 'init.1.steps'");
  EXPECT_EQ(e.line(), 4);
}

TEST(ValidateObject, Choice) {
  const InputError e = cpm_error("steps = 5\nneighbourhood = \"hex\"\n");
  EXPECT_STREQ(e.what(),
               "'cpm.neighbourhood' must be one of \"moore\", \"von_neumann\" (got \"hex\")");
  EXPECT_EQ(validate_cpm("steps = 5\nneighbourhood = \"von_neumann\"\n").text("neighbourhood"),
            "von_neumann");
}

TEST(ValidateObject, PerKindNumberOrTable) {
  EXPECT_EQ(validate_cpm("steps = 5\ntarget_area = 40\n").per_kind("target_area"),
            (std::map<std::string, double>{{"*", 40.0}}));
  EXPECT_EQ(
      validate_cpm("steps = 5\ntarget_area = {cell = 40, wall = 60.5}\n").per_kind("target_area"),
      (std::map<std::string, double>{{"cell", 40.0}, {"wall", 60.5}}));
}

TEST(ValidateObject, KindPairsAreSorted) {
  const ParamValues values =
      validate_cpm("steps = 5\nadhesion = {\"cell:medium\" = 16, \"b:a\" = 2, \"x:x\" = 3}\n");
  using Pairs = std::map<std::pair<std::string, std::string>, double>;
  EXPECT_EQ(values.kind_pairs("adhesion"),
            (Pairs{{{"cell", "medium"}, 16.0}, {{"a", "b"}, 2.0}, {{"x", "x"}, 3.0}}));
}

TEST(ValidateObject, KindPairGivenTwiceIsAnError) {
  const InputError e = cpm_error("steps = 5\nadhesion = {\"a:b\" = 1, \"b:a\" = 2}\n");
  EXPECT_STREQ(e.what(), "'cpm.adhesion' gives the pair a:b twice (\"a:b\" and \"b:a\")");
}

TEST(ValidateObject, ParamValuesKnowTheLines) {
  const ParamValues values = validate_cpm("\nsteps = 5\n");
  EXPECT_EQ(values.line_of("steps"), 4);
  EXPECT_EQ(values.line_of("temperature"), 0);  // filled in from the default
  EXPECT_EQ(values.line_of("nonexistent"), 0);

  const InputError at_key = values.error("steps", "too many steps");
  EXPECT_EQ(at_key.located_message(), "net.toml:4: too many steps");
  EXPECT_EQ(at_key.key(), "cpm.steps");
  // A default or absent key is reported at its table.
  EXPECT_EQ(values.error("temperature", "bad").line(), 2);
  EXPECT_EQ(values.error("nonexistent", "bad").line(), 2);
}

TEST(ValidateObject, ResolvedTableKeepsNestedLines) {
  const ParamValues values = validate_cpm(
      "steps = 5\n"
      "position = [\n"
      "  1,\n"
      "  2,\n"
      "]\n"
      "[cpm.target_area]\n"
      "cell = 40\n");
  const toml::table& table = values.table();
  EXPECT_EQ(table.source().begin.line, 2u);
  EXPECT_EQ(table["position"][1].node()->source().begin.line, 6u);
  EXPECT_EQ(table["target_area"].node()->source().begin.line, 8u);
  EXPECT_EQ(table["target_area"]["cell"].node()->source().begin.line, 9u);
  EXPECT_EQ(table["target_area"].as_table()->is_inline(), false);
  EXPECT_EQ(*table["steps"].node()->source().path, kFile);
  EXPECT_EQ(table["steps"].node()->source().begin.column, 9u);  // where `5` starts
}

TEST(ValidateObject, InvalidSpecDefaultIsAProgrammingError) {
  ObjectSpec spec;
  spec.type = "broken";
  spec.params = {param("x", ParamType::kReal, "5", std::nullopt, 1.0),
                 param("y", ParamType::kReal, "not toml")};
  const toml::table empty;
  EXPECT_THROW(validate_object(empty, spec, kFile, ""), std::logic_error);
  spec.params.erase(spec.params.begin());
  EXPECT_THROW(validate_object(empty, spec, kFile, ""), std::logic_error);
}

TEST(ParamValues, AbsentKeyIsALogicError) {
  const ParamValues values = validate_cpm("steps = 5\n");
  EXPECT_THROW(values.real("nonexistent"), std::logic_error);
  EXPECT_THROW(values.integer("temperature"), std::logic_error);  // wrong type: also a bug
}

TEST(ParseOverride, SplitsAtTheFirstEquals) {
  const Override o = parse_override(" cpm.temperature = 12.5 ");
  EXPECT_EQ(o.path, "cpm.temperature");
  EXPECT_EQ(o.value_text, "12.5");
  const Override nested = parse_override("output.name=a=b");
  EXPECT_EQ(nested.path, "output.name");
  EXPECT_EQ(nested.value_text, "a=b");
}

TEST(ParseOverride, RejectsTextWithoutKeyOrEquals) {
  for (const std::string text : {"cpm.temperature", "=5", "  = 5", ""}) {
    SCOPED_TRACE(text);
    const InputError e = expect_input_error([&] { parse_override(text); });
    EXPECT_EQ(e.what(), "expected KEY=VALUE, got '" + text + "'");
    EXPECT_EQ(e.file(), "--set");
    EXPECT_EQ(e.line(), 0);
  }
}

class ApplyOverride : public ::testing::Test {
 protected:
  void set(const std::string& text) { apply_override(root_, parse_override(text)); }

  toml::table root_ = parse(
      "[cpm]\n"
      "temperature = 1\n"
      "\n"
      "[[init]]\n"
      "kind = \"a\"\n"
      "count = 1\n"
      "\n"
      "[[init]]\n"
      "kind = \"b\"\n"
      "count = 2\n");
};

TEST_F(ApplyOverride, ReplacesAValue) {
  set("cpm.temperature=2.5");
  EXPECT_EQ(root_["cpm"]["temperature"].value<double>(), 2.5);
}

TEST_F(ApplyOverride, IndexesArrays) {
  set("init.1.count = 7");
  EXPECT_EQ(root_["init"][1]["count"].value<std::int64_t>(), 7);
  EXPECT_EQ(root_["init"][0]["count"].value<std::int64_t>(), 1);
  set("init.0 = 3");
  EXPECT_EQ(root_["init"][0].value<std::int64_t>(), 3);
}

TEST_F(ApplyOverride, BareWordIsAString) {
  set("init.0.kind=cell");
  EXPECT_EQ(root_["init"][0]["kind"].value<std::string>(), "cell");
  set("init.0.kind=\"two words\"");
  EXPECT_EQ(root_["init"][0]["kind"].value<std::string>(), "two words");
  set("init.0.kind=1.2.3");
  EXPECT_EQ(root_["init"][0]["kind"].value<std::string>(), "1.2.3");
}

TEST_F(ApplyOverride, ParsesTomlValues) {
  set("cpm.periodic=true");
  set("cpm.position=[1, 2.5]");
  set("cpm.target_area={cell = 3}");
  EXPECT_EQ(root_["cpm"]["periodic"].value<bool>(), true);
  EXPECT_EQ(root_["cpm"]["position"][1].value<double>(), 2.5);
  EXPECT_EQ(root_["cpm"]["target_area"]["cell"].value<std::int64_t>(), 3);
}

TEST_F(ApplyOverride, CreatesIntermediateTables) {
  set("output.png.every = 100");
  EXPECT_EQ(root_["output"]["png"]["every"].value<std::int64_t>(), 100);
  EXPECT_FALSE(root_["output"].as_table()->is_inline());
  // Written as sections in the resolved scenario.
  EXPECT_NE(format_toml(root_).find("[output.png]"), std::string::npos);
}

TEST_F(ApplyOverride, MissingArrayElementIsAnError) {
  const InputError e = expect_input_error([&] { set("init.2.count=1"); });
  EXPECT_STREQ(e.what(), "no element 2 in 'init'");
  EXPECT_EQ(e.file(), "--set");
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.key(), "init.2.count");

  const InputError missing = expect_input_error([&] { set("cells.0.kind=a"); });
  EXPECT_STREQ(missing.what(), "no element 0 in 'cells'");
}

TEST_F(ApplyOverride, PathThroughAValueOrArrayIsAnError) {
  EXPECT_STREQ(expect_input_error([&] { set("cpm.temperature.x=1"); }).what(),
               "'cpm.temperature' is an integer, not a table");
  EXPECT_STREQ(expect_input_error([&] { set("init.first.count=1"); }).what(),
               "'init' is an array: expected an element number, got 'first'");
  EXPECT_STREQ(expect_input_error([&] { set("cpm..temperature=1"); }).what(),
               "invalid key 'cpm..temperature'");
}

TEST_F(ApplyOverride, ValidationErrorsPointAtSet) {
  set("cpm.temperature=hot");
  const InputError e = expect_input_error(
      [&] { validate_object(*root_["cpm"].as_table(), test_spec(), kFile, "cpm"); });
  // `steps` is missing too, but type errors are reported before missing keys.
  EXPECT_EQ(e.located_message(), "--set: 'cpm.temperature' must be a real number (got string)");
  EXPECT_EQ(e.line(), 0);
}

TEST_F(ApplyOverride, OverriddenKeysOfParamValuesPointAtSet) {
  set("cpm.steps=10");
  const ParamValues values = validate_object(*root_["cpm"].as_table(), test_spec(), kFile, "cpm");
  EXPECT_EQ(values.integer("steps"), 10);
  EXPECT_EQ(values.line_of("steps"), 0);
  EXPECT_EQ(values.error("steps", "too many").located_message(), "--set: too many");
  EXPECT_EQ(values.error("temperature", "too hot").located_message(), "net.toml:2: too hot");
}

TEST_F(ApplyOverride, TableCreatedBySetIsLocatedAtSet) {
  set("energy.temperature=3");
  const InputError e = expect_input_error(
      [&] { validate_object(*root_["energy"].as_table(), test_spec(), kFile, "energy"); });
  EXPECT_EQ(e.located_message(), "--set: missing required key 'energy.steps'");
}

class TomlFile : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (std::filesystem::path(::testing::TempDir()) / name).string();
    std::ofstream(path) << text;
    return path;
  }
};

TEST_F(TomlFile, LoadsWithLines) {
  const std::string path = write("validate_test_good.toml", "# comment\n\n[cpm]\nsteps = 5\n");
  const toml::table root = load_toml_file(path);
  const ParamValues values = validate_object(*root["cpm"].as_table(), test_spec(), path, "cpm");
  EXPECT_EQ(values.line_of("steps"), 4);
  EXPECT_EQ(values.error("steps", "x").located_message(), path + ":4: x");
}

TEST_F(TomlFile, MalformedFileGivesTheLine) {
  const std::string path = write("validate_test_bad.toml", "a = 1\n\nb = = 2\n");
  const InputError e = expect_input_error([&] { load_toml_file(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "");
  EXPECT_FALSE(std::string(e.what()).empty());
}

TEST_F(TomlFile, MissingFile) {
  const std::string path = (std::filesystem::path(::testing::TempDir()) / "no_such.toml").string();
  const InputError e = expect_input_error([&] { load_toml_file(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.line(), 0);
  EXPECT_STREQ(e.what(), "cannot open scenario file: No such file or directory");
}

TEST_F(TomlFile, DirectoryIsNotAFile) {
  const InputError e = expect_input_error([&] { load_toml_file(::testing::TempDir()); });
  EXPECT_STREQ(e.what(), "cannot open scenario file: it is a directory");
}

TEST(FormatToml, RoundTrips) {
  const toml::table root = parse(
      "title = \"net\"\n"
      "[cpm]\n"
      "temperature = 0.1\n"
      "adhesion = {\"a:b\" = 2.0}\n"
      "[[init]]\n"
      "position = [1, 2]\n");
  const std::string text = format_toml(root);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(toml::parse(text), root);
  EXPECT_NE(text.find("[[init]]"), std::string::npos);
}

TEST(FormatToml, ResolvedTableRoundTrips) {
  const ParamValues values = validate_cpm("steps = 5\n");
  EXPECT_EQ(toml::parse(format_toml(values.table())), values.table());
}

TEST(ClosestMatch, SuggestsOnlyPlausibleTypos) {
  const std::vector<std::string> keys = {"temperature", "steps", "neighbourhood"};
  EXPECT_EQ(closest_match("temprature", keys), "temperature");
  EXPECT_EQ(closest_match("neighborhood", keys), "neighbourhood");
  EXPECT_EQ(closest_match("step", keys), "steps");
  EXPECT_EQ(closest_match("colour", keys), std::nullopt);
  EXPECT_EQ(closest_match("x", {}), std::nullopt);
  // Short words allow two edits; long words a third of their length.
  EXPECT_EQ(closest_match("ab", {"abcd"}), "abcd");
  EXPECT_EQ(closest_match("ab", {"abcde"}), std::nullopt);
  EXPECT_EQ(closest_match("abcdefghijkl", {"abcdefghWXYZ"}), "abcdefghWXYZ");
  EXPECT_EQ(closest_match("abcdefghijkl", {"abcdefgVWXYZ"}), std::nullopt);
  EXPECT_EQ(closest_match("cat", {"bat", "cut"}), "bat");  // ties: the first candidate
}

}  // namespace
}  // namespace cellmatrix
