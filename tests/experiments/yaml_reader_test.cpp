#include "experiments/yaml_reader.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace {

sdre::YamlValue parse(const std::string& text) { return sdre::parse_yaml_string(text, "f.yaml"); }

// The message of what `read` throws on the value of key `a` of `text`.
template <class Read>
std::string error_of(const std::string& text, Read read) {
  try {
    read(parse(text).required("a"));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

std::string parse_error(const std::string& text) {
  try {
    parse(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

double number(const std::string& scalar) { return parse("a: " + scalar).required("a").as_double(); }

}  // namespace

TEST_CASE("yaml reader: numbers are decimal and finite") {
  CHECK(number("1") == 1.0);
  CHECK(number("-2.5") == -2.5);
  CHECK(number("+3") == 3.0);
  CHECK(number("1e-3") == 0.001);
  CHECK(number("1E3") == 1000.0);
  CHECK(number(".5") == 0.5);
  CHECK(number("5.") == 5.0);
  CHECK(number("'7'") == 7.0);  // quoted, as before
  CHECK(number("0.1") == 0.1);  // correctly rounded
  CHECK(number("2.2250738585072014e-308") == 2.2250738585072014e-308);
  CHECK(number("4e-320") == 4e-320);  // subnormal
  CHECK(number("1e-400") == 0.0);     // below double's range: zero, as yaml-cpp read it
  CHECK(std::signbit(number("-1e-400")));
  CHECK(number("\"5\\r\"") == 5.0);  // trailing white space in a quoted scalar
  CHECK(number("\"5\\t\\n\"") == 5.0);
  const auto as_double = [](const sdre::YamlValue& v) { return v.as_double(); };
  for (const char* bad : {"0x10", "1_000", "1e400", ".inf", "-.inf", ".nan", "abc", "5e", "''",
                          "1 2", "+-1", "--1", "' 1'"}) {
    INFO(bad);
    const std::string e = error_of(std::string("a: ") + bad, as_double);
    CHECK_THAT(e, Catch::StartsWith("f.yaml:1:4 (key 'a'): expected a finite number, got '"));
  }
  CHECK_THAT(error_of("a: [1]", as_double), Catch::Contains("expected a number, got a list of 1"));
  CHECK_THAT(error_of("a: {b: 1}", as_double), Catch::Contains("expected a number, got a mapping"));
}

TEST_CASE("yaml reader: an empty value, ~ and null are nothing; quoted they are text") {
  const auto as_double = [](const sdre::YamlValue& v) { return v.as_double(); };
  for (const char* empty : {"a:", "a: ~", "a: null", "a: Null", "a: NULL"}) {
    INFO(empty);
    const sdre::YamlValue a = parse(empty).required("a");
    CHECK_FALSE(a.is_scalar());
    CHECK_FALSE(a.is_map());
    CHECK_FALSE(a.is_sequence());
    CHECK_THAT(error_of(empty, as_double), Catch::EndsWith("expected a number, got nothing"));
  }
  CHECK(parse("a: 'null'").required("a").as_string() == "null");
  CHECK(parse("a: \"~\"").required("a").as_string() == "~");
  CHECK(parse("a: nothing").required("a").as_string() == "nothing");
}

TEST_CASE("yaml reader: booleans in lower, upper or capitalised case") {
  const auto boolean = [](const std::string& s) {
    return parse("a: " + s).required("a").as_bool();
  };
  for (const char* yes : {"true", "True", "TRUE", "yes", "Yes", "on", "ON", "y", "Y"}) {
    INFO(yes);
    CHECK(boolean(yes));
  }
  for (const char* no : {"false", "False", "FALSE", "no", "NO", "off", "Off", "n", "N"}) {
    INFO(no);
    CHECK_FALSE(boolean(no));
  }
  const auto as_bool = [](const sdre::YamlValue& v) { return v.as_bool(); };
  for (const char* bad : {"tRue", "1", "0", "yep", "~", "[true]"}) {
    INFO(bad);
    CHECK_THAT(error_of(std::string("a: ") + bad, as_bool),
               Catch::Contains("expected true or false"));
  }
}

TEST_CASE("yaml reader: values know their file, line, column and key path") {
  const sdre::YamlValue root = parse("x: 1\nb:\n  c: [1, 2, oops]\n  d: {e: 5}\n");
  const sdre::YamlValue c = root.required("b").required("c");
  CHECK(c.where() == "f.yaml:3:6 (key 'b.c')");
  CHECK(c[2].where() == "f.yaml:3:13 (key 'b.c[2]')");
  CHECK(root.required("b").required("d").required("e").as_double() == 5.0);
  CHECK_THROWS_WITH(c.as_vector(),
                    "f.yaml:3:13 (key 'b.c[2]'): expected a finite number, got 'oops'");
  CHECK_THROWS_WITH(c[3], Catch::Contains("expected a list with an entry 3, got a list of 3"));
  CHECK_THROWS_WITH(root.required("y"), "f.yaml:1:1: missing required key 'y'");
  CHECK_THROWS_WITH(c.required("y"), Catch::Contains("expected a mapping with the key 'y'"));
  CHECK_FALSE(root.has("y"));
  CHECK_FALSE(root.optional("y").has_value());
  CHECK(root.has("x"));
  CHECK(root.keys() == std::vector<std::string>{"x", "b"});
  CHECK(root.size_of_map() == 2);
  CHECK(c.size_of_map() == 0);
  // A value keeps its document: the root may go first.
  std::optional<sdre::YamlValue> kept;
  {
    const sdre::YamlValue gone = parse("a: {b: [3, 4]}");
    kept = gone.required("a").required("b")[1];
  }
  CHECK(kept->as_double() == 4.0);
}

TEST_CASE("yaml reader: a mapping's keys are declared, plain and given once") {
  const sdre::YamlValue root = parse("a: 1\nb: 2\n");
  CHECK_NOTHROW(root.allow_only({"a", "b", "c"}));
  CHECK_THROWS_WITH(root.allow_only({"a", "c"}),
                    "f.yaml:2:1 (key 'b'): expected one of the keys {a, c}, got 'b'");
  CHECK_THROWS_WITH(parse("? [1, 2]\n: 3\n").keys(),
                    Catch::Contains("expected a key that is a plain name, got a list of 2"));
  CHECK_THROWS_WITH(parse("~: 3\n").allow_only({"a"}),
                    Catch::Contains("expected a key that is a plain name, got nothing"));
  CHECK(parse_error("a: 1\nb:\n  c: 2\n  c: 3\n") ==
        "f.yaml:4:3: the key 'c' is given twice in one mapping (first at line 3)");
  CHECK_THAT(parse_error("{k1: 0, k2: 0, k3: 0, k4: 0, k5: 0, k6: 0, k7: 0, k8: 0, k9: 0, k10: "
                         "0, k11: 0, k12: 0, k13: 0, k14: 0, k15: 0, k16: 0, k17: 0, k2: 0}"),
             Catch::Contains("the key 'k2' is given twice"));
  CHECK(parse_error("a: 1\n'a': 2\n") ==
        "f.yaml:2:1: the key 'a' is given twice in one mapping (first at line 1)");
}

TEST_CASE("yaml reader: anchors and aliases are read where they are used") {
  const sdre::YamlValue root = parse("a: &row [1, 2]\nm: [*row, *row]\n");
  CHECK(root.required("m").as_matrix() == Eigen::Matrix2d{{1, 2}, {1, 2}});
  CHECK_THROWS_WITH(parse("a: *nowhere\n"), Catch::Contains("YAML syntax error"));
}

TEST_CASE("yaml reader: syntax errors and a second document are errors with the line") {
  CHECK_THAT(parse_error("a: 1\nb: [1, 2\n"),
             Catch::StartsWith("f.yaml:3:1: YAML syntax error: did not find expected ',' or ']'"));
  CHECK_THAT(parse_error("a: 1\n b: 2\n"), Catch::StartsWith("f.yaml:2:3: YAML syntax error: "));
  // Text that is not UTF-8 (a Latin-1 degree sign in a comment): the line of the byte.
  CHECK(parse_error("a: 1\nb: 2 # \xb0\n") ==
        "f.yaml:2:8: not YAML text: invalid leading UTF-8 octet (byte 0xb0); YAML files are "
        "UTF-8 text");
  CHECK_THAT(parse_error("a: 1\nb: \"\xc2\xb0\" # \xb0\n"),  // a degree sign, then a bad byte
             Catch::StartsWith("f.yaml:2:10: not YAML text"));
  CHECK_THAT(parse_error("a: 1\n\nb: \x01\n"),
             Catch::StartsWith("f.yaml:3:4: not YAML text: control characters are not allowed"));
  CHECK(parse_error("a: 1\n---\nb: 2\n") ==
        "f.yaml:3:1: a second YAML document (one document a file is read)");
  CHECK(parse_error("a: 1\n---\n---\nb: 2\n") ==
        "f.yaml:4:1: a second YAML document (one document a file is read)");
  CHECK_THAT(parse_error("a: 1\n---\nb: [\n"), Catch::Contains("YAML syntax error"));
  // An empty second document (a trailing ---, or comments only) holds nothing to lose.
  CHECK(parse("a: 1\n---\n").required("a").as_double() == 1.0);
  CHECK(parse("a: 1\n---\n# nothing\n").required("a").as_double() == 1.0);
  CHECK(parse_error("a: &x 1\nb: &x 2\n") ==
        "f.yaml:2:4: YAML syntax error: found duplicate anchor; first occurrence at line 1, "
        "second occurrence here");
  // An empty text is an empty document: nothing, whose keys are missing.
  const sdre::YamlValue empty = parse("");
  CHECK_FALSE(empty.is_map());
  CHECK_THROWS_WITH(empty.required("a"),
                    "f.yaml: expected a mapping with the key 'a', got nothing");
  CHECK_NOTHROW(parse("# only a comment\n"));
  CHECK_NOTHROW(parse("---\na: 1\n...\n"));
}
