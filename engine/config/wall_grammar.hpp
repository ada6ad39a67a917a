#pragma once
// The wall grammar, in one table: every key of a wall mapping (walls.lo / walls.hi) with its
// type, default, range and meaning; the run-config keys whose values walls take by default;
// the named walls and the wall classes. The parser, validate(), wall_params(), wall_label()
// and `chute walls --json` read it. The workflow reads what `chute walls --json` prints,
// committed as workflows/schemas/wall_grammar.json (a test fails when the two differ).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/wall_class.hpp"

namespace chutewave {

// Defaults that are values of their own (the others come from another config key). The structs
// of config.hpp start from them too.
inline constexpr double default_target_coverage = 0.82;
// Densest target_coverage asked of a random wall layer: a disordered monolayer jams near 0.84.
inline constexpr double max_target_coverage = 0.85;

enum class WallValue { word, number, integer };

struct WallKeyRule {
  std::string_view key{};
  WallValue type = WallValue::number;
  std::vector<std::string_view> words{};  // a word key's valid values, in its enum's order
  std::optional<double> min{}, max{};     // a number's range (integers: min only)
  bool min_open = false, max_open = false;
  bool required = false;
  // The default: a word, a number, or the value of another config key (default_from).
  std::string_view default_word{};
  std::optional<double> default_number{};
  std::string_view default_from{};
  std::string_view geometry{};               // "bumpy": bumpy walls only; empty: every wall
  std::vector<std::string_view> lattices{};  // the lattices that take it; empty: every lattice
  std::string_view unit{};
  std::string_view meaning{};
  std::string_view range_note{};  // why the range is what it is, shown with it
};

// The keys of a wall mapping, in the order of the workflow's walls labels.
const std::vector<WallKeyRule>& wall_keys();
// The run-config keys (dotted) whose values walls take by default, with their own ranges.
const std::vector<WallKeyRule>& wall_inherited_keys();
// The rule of one wall key or inherited key; throws std::out_of_range for another name.
const WallKeyRule& wall_key(std::string_view key);

// A named wall: the mapping it stands for, each value a word, a number, or another key's.
struct NamedWallValue {
  std::string_view key{};
  std::string_view word{};
  std::optional<double> number{};
  std::string_view from{};
};
struct NamedWall {
  std::string_view name{};
  std::vector<NamedWallValue> mapping{};
  std::string_view meaning{};
};
const std::vector<NamedWall>& named_walls();

// A wall's class (FR, FS, BR, BS): wall_classes() of common/wall_class.hpp.

// Index of `word` in a word key's values, or -1.
int word_index(const WallKeyRule& rule, std::string_view word);
// "flat, bumpy"
std::string words_text(const WallKeyRule& rule);
// Whether a number lies in the rule's range, and the range in words for `name`:
// "0 <= name < 1", "name > 0".
bool in_range(const WallKeyRule& rule, double value);
std::string range_text(const WallKeyRule& rule, const std::string& name);

// The grammar as JSON (`chute walls --json`): keys, inherited keys, named walls, classes.
std::string wall_grammar_json();

}  // namespace chutewave
