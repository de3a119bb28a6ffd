#include "script.h"

#include <cmath>
#include <map>
#include <sstream>

#include "framefield/core/error.h"

namespace framefield::view {
namespace {

/// Numbers (minimum, maximum), whether a text argument comes first, and for point
/// lists the count of leading numbers after which the rest come in (x, y) pairs.
struct Arity {
  int min_numbers, max_numbers;
  bool text;
  int pairs_after = -1;
};

constexpr int kMaxPointNumbers = 2 * 4096 + 1;

const std::map<std::string, Arity>& commands() {
  static const std::map<std::string, Arity> table = {
      {"open", {0, 0, true}},       {"add-point", {3, 3, false}}, {"add-pin", {2, 2, false}},
      {"click", {2, 2, false}},     {"drag", {4, 5, false}},      {"key", {0, 0, true}},
      {"set-scale", {3, 3, false}}, {"view", {0, 0, true}},       {"save", {0, 0, true}},
      {"export", {0, 0, true}},     {"screenshot", {0, 0, true}}, {"wait", {0, 0, false}},
      {"sleep", {1, 1, false}},     {"quit", {0, 0, false}},
      {"double-click", {2, 2, false}}, {"pick", {0, 0, true}},
      {"dialog-filter", {0, 0, true}},
      {"add-polygon", {6, kMaxPointNumbers - 1, false, 0}},
      {"add-stroke", {5, kMaxPointNumbers, false, 1}}};
  return table;
}

}  // namespace

std::vector<ScriptCommand> parse_script(const std::string& text, const std::string& source) {
  std::vector<ScriptCommand> out;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    ScriptCommand c;
    c.line = number;
    if (!(words >> c.name)) continue;
    const std::string where = source + ":" + std::to_string(number) + ": ";
    const auto it = commands().find(c.name);
    if (it == commands().end()) throw InvalidInput(where + "unknown command '" + c.name + "'");
    const Arity a = it->second;
    if (a.text && !(words >> c.text)) throw InvalidInput(where + c.name + " needs a name");
    std::string word;
    while (words >> word) {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(word, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != word.size() || !std::isfinite(v))
        throw InvalidInput(where + "'" + word + "' is not a finite number");
      c.numbers.push_back(v);
    }
    const int n = static_cast<int>(c.numbers.size());
    if (n < a.min_numbers || n > a.max_numbers)
      throw InvalidInput(where + c.name + " takes " + std::to_string(a.min_numbers) +
                         (a.max_numbers != a.min_numbers ? "-" + std::to_string(a.max_numbers) : "") +
                         " numbers (got " + std::to_string(n) + ")");
    if (a.pairs_after >= 0 && (n - a.pairs_after) % 2 != 0)
      throw InvalidInput(where + c.name + ": the points need an x and a y each (got " +
                         std::to_string(n - a.pairs_after) + " coordinates)");
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace framefield::view
