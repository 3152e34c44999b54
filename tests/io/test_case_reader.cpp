// CaseReader: typed getters and every error path, each checked for file, line and key.
#include <catch2/catch.hpp>

#include <string>

#include "io/CaseReader.hpp"

using oredem::Quantity;
using oredem::Bound;
using oredem::io::CaseError;
using oredem::io::CaseNode;
using oredem::io::CaseReader;

namespace {

const std::string kData = std::string(OREDEM_SOURCE_DIR) + "/tests/io/data/";

/// Runs \p f, which must throw a CaseError at FILE:LINE for KEY whose message holds \p fragment.
template <class F>
void check_error(F&& f, const std::string& file, int line, const std::string& key, const std::string& fragment) {
  try {
    f();
  } catch (const CaseError& e) {
    const std::string what = e.what();
    INFO("what(): " << what);
    CHECK(e.file() == file);
    CHECK(e.line() == line);
    CHECK(e.key() == key);
    const std::string prefix =
        file + ":" + std::to_string(line) + ": " + (key.empty() ? std::string() : "key '" + key + "': ");
    CHECK(what.rfind(prefix, 0) == 0);
    CHECK(what.find(fragment) != std::string::npos);
    CHECK(e.message().find(fragment) != std::string::npos);
    return;
  }
  FAIL("no CaseError was thrown (expected one at " << file << ":" << line << " for key '" << key << "')");
}

CaseNode parse(const std::string& text) { return CaseReader::from_string(text, "inline.yaml").root(); }

}  // namespace

TEST_CASE("case reader: typed getters read a good file", "[io][case]") {
  const CaseReader reader = CaseReader::from_file(kData + "reader_good.yaml");
  CHECK(reader.file() == kData + "reader_good.yaml");
  const CaseNode root = reader.root();
  root.check_keys({"name", "seed", "threads", "enabled", "ball", "speeds", "sizes", "mode"});
  CHECK(root.string("name") == "drop ball");
  CHECK(root.integer("seed") == 42);
  CHECK(root.integer("threads", Bound::positive) == 2);
  CHECK(root.boolean("enabled"));
  CHECK(root.boolean_or("verbose", false) == false);
  CHECK(root.enumeration("mode", {"choke", "metered"}) == "choke");
  enum class Mode { choke, metered };
  CHECK(root.enumeration<Mode>("mode", {{"choke", Mode::choke}, {"metered", Mode::metered}}) == Mode::choke);
  CHECK(root.enumeration_or<Mode>("other_mode", {{"choke", Mode::choke}}, Mode::metered) == Mode::metered);

  const CaseNode ball = root.map("ball");
  CHECK(ball.key() == "ball");
  CHECK(ball.line() == 6);
  CHECK(ball.quantity("diameter", Quantity::length, Bound::positive) == 88e-3);
  CHECK(ball.quantity("mass", Quantity::mass) == 2.78);
  CHECK(ball.quantity("drop", Quantity::length, Bound::any, "m") == 0.11);  // bare, with a default unit
  CHECK(ball.quantity_or("height", Quantity::length, 1.5) == 1.5);
  CHECK(!ball.optional_quantity("height", Quantity::length).has_value());
  CHECK(ball.optional_quantity("mass", Quantity::mass).value() == 2.78);
  CHECK(ball.child("mass").line() == 8);
  CHECK(ball.child("mass").key() == "ball.mass");
  CHECK(ball.has("mass"));
  CHECK(!ball.has("height"));

  const auto speeds = root.sequence("speeds");
  REQUIRE(speeds.size() == 2);
  CHECK(speeds[1].key() == "speeds[1]");
  CHECK(speeds[1].line() == 10);
  CHECK(speeds[1].as_quantity(Quantity::angular_velocity) == Approx(281 * 2 * 3.14159265358979323846 / 60));
  const std::vector<double> sizes = root.child("sizes").as_numbers(3, Bound::positive);
  CHECK(sizes == std::vector<double>{4.75, 6.3, 9.5});
  CHECK(root.number_or("missing", 7.5) == 7.5);
  CHECK(root.integer_or("missing", 3) == 3);
  CHECK(root.string_or("missing", "x") == "x");
  CHECK(!root.optional_number("missing").has_value());

  const auto entries = ball.entries();
  REQUIRE(entries.size() == 3);
  CHECK(entries[0].first == "diameter");
  CHECK(entries[2].first == "drop");
}

TEST_CASE("case reader: an unknown key names its line and the closest allowed key", "[io][case]") {
  const CaseNode root = parse("ball:\n  diameter: 88 mm\n  mas: 2.78 kg\n");
  check_error([&] { root.map("ball").check_keys({"diameter", "mass"}); }, "inline.yaml", 3, "ball.mas",
              "unknown key 'mas' (did you mean 'mass'?); allowed keys: diameter, mass");
  // Far from every allowed key: no suggestion, but the list.
  const CaseNode r2 = parse("a: 1\nzzzzzzzz: 2\n");
  check_error([&] { r2.check_keys({"a", "b"}); }, "inline.yaml", 2, "zzzzzzzz", "unknown key 'zzzzzzzz'; allowed keys: a, b");
  // Case is ignored for the suggestion.
  const CaseNode r3 = parse("Density: 1\n");
  check_error([&] { r3.check_keys({"density"}); }, "inline.yaml", 1, "Density", "(did you mean 'density'?)");
}

TEST_CASE("case reader: a missing required key names the parent's line", "[io][case]") {
  const CaseNode root = parse("name: x\nball:\n  diameter: 88 mm\n");
  check_error([&] { root.map("ball").quantity("mass", Quantity::mass); }, "inline.yaml", 2, "ball.mass",
              "missing required key");
  check_error([&] { root.string("seed"); }, "inline.yaml", 1, "seed", "missing required key");
}

TEST_CASE("case reader: wrong types", "[io][case]") {
  const CaseNode root = parse("a:\n  b: 1\nlist: [1, 2]\nword: abc\nempty:\nnum: 3\n");
  check_error([&] { root.number("a"); }, "inline.yaml", 1, "a", "expected a number, got a map");
  check_error([&] { root.quantity("list", Quantity::length); }, "inline.yaml", 3, "list",
              "expected a length, got a sequence");
  check_error([&] { root.number("word"); }, "inline.yaml", 4, "word", "expected a number, got 'abc'");
  check_error([&] { root.number("empty"); }, "inline.yaml", 5, "empty", "expected a number, got an empty value");
  check_error([&] { root.map("word"); }, "inline.yaml", 4, "word", "expected a map of keys, got the value 'abc'");
  check_error([&] { root.sequence("num"); }, "inline.yaml", 6, "num", "expected a sequence, got the value '3'");
  check_error([&] { root.child("list").as_numbers(3); }, "inline.yaml", 3, "list",
              "expected a sequence of 3 values, got 2");
  check_error([&] { root.string("a"); }, "inline.yaml", 1, "a", "expected a string, got a map");
  check_error([&] { root.boolean("word"); }, "inline.yaml", 4, "word", "expected true or false, got 'abc'");
  check_error([&] { parse("- 1\n- 2\n").check_keys({"a"}); }, "inline.yaml", 1, "", "expected a map of keys, got a sequence");
  check_error([&] { parse("a: [1, x]\n").child("a").as_numbers(); }, "inline.yaml", 1, "a[1]", "expected a number, got 'x'");
}

TEST_CASE("case reader: bad units and wrong dimensions", "[io][case]") {
  const CaseNode root = parse("d: 5 furlongs\nm: 5 kg\nbare: 5.5\n");
  check_error([&] { root.quantity("d", Quantity::length); }, "inline.yaml", 1, "d", "unknown unit 'furlongs'");
  check_error([&] { root.quantity("m", Quantity::length); }, "inline.yaml", 2, "m",
              "wrong dimension in '5 kg': expected a length (m), got a mass (kg)");
  check_error([&] { root.quantity("bare", Quantity::length); }, "inline.yaml", 3, "bare", "a length needs a unit");
}

TEST_CASE("case reader: integers and bounds", "[io][case]") {
  const CaseNode root = parse("n: 2.5\nm: 3.0\nneg: -4\nd: -5 mm\nzero: 0\nbig: 99999999999999999999\n");
  check_error([&] { root.integer("n"); }, "inline.yaml", 1, "n", "expected an integer, got '2.5'");
  check_error([&] { root.integer("m"); }, "inline.yaml", 2, "m", "expected an integer, got '3.0'");
  CHECK(root.integer("neg") == -4);
  check_error([&] { root.integer("neg", Bound::positive); }, "inline.yaml", 3, "neg", "must be positive, got -4");
  check_error([&] { root.number("neg", Bound::non_negative); }, "inline.yaml", 3, "neg", "must not be negative, got -4");
  check_error([&] { root.quantity("d", Quantity::length, Bound::positive); }, "inline.yaml", 4, "d",
              "must be positive, got '-5 mm'");
  check_error([&] { root.number("zero", Bound::positive); }, "inline.yaml", 5, "zero", "must be positive, got 0");
  CHECK(root.number("zero", Bound::non_negative) == 0.0);
  check_error([&] { root.integer("big"); }, "inline.yaml", 6, "big", "integer out of range");
}

TEST_CASE("case reader: enumerations list the allowed words", "[io][case]") {
  const CaseNode root = parse("a: 1\nmodel: tavars\n");
  check_error([&] { root.enumeration("model", {"tavares", "ab_t10", "unbreakable"}); }, "inline.yaml", 2, "model",
              "unknown value 'tavars' (did you mean 'tavares'?); allowed: tavares, ab_t10, unbreakable");
}

TEST_CASE("case reader: duplicate keys", "[io][case]") {
  const CaseNode root = parse("a: 1\nb: 2\na: 3\n");
  check_error([&] { root.number("a"); }, "inline.yaml", 3, "a", "duplicate key (first at line 1)");
  check_error([&] { root.check_keys({"a", "b"}); }, "inline.yaml", 3, "a", "duplicate key (first at line 1)");
}

TEST_CASE("case reader: require() and fail() report at the node", "[io][case]") {
  const CaseNode root = parse("x:\n  e: 1.5\n");
  const CaseNode e = root.map("x").child("e");
  check_error([&] { e.require(e.as_number() <= 1, "must not exceed 1"); }, "inline.yaml", 2, "x.e", "must not exceed 1");
}

TEST_CASE("case reader: YAML syntax errors and missing files", "[io][case]") {
  const std::string path = kData + "syntax_error.yaml";
  check_error([&] { CaseReader::from_file(path); }, path, 5, "", "YAML syntax error");
  check_error([&] { CaseReader::from_string("a: 1\nb: [1, 2\n", "inline.yaml"); }, "inline.yaml", 3, "", "YAML syntax error");
  check_error([&] { CaseReader::from_string("a: 1\nb: c: d\n", "inline.yaml"); }, "inline.yaml", 2, "", "YAML syntax error");
  const std::string missing = kData + "no_such_file.yaml";
  try {
    CaseReader::from_file(missing);
    FAIL("no error for a missing file");
  } catch (const CaseError& e) {
    CHECK(std::string(e.what()) == missing + ": cannot open the file");
    CHECK(e.line() == 0);
  }
}
