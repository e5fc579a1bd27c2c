#include "prestage_configs.hpp"

#include <sstream>

namespace lfr::tools {
namespace {

using Set = std::vector<std::uint16_t>;

// a, a + step, ... up to and including b.
Set range(int a, int b, int step = 5) {
  Set s;
  for (int x = a; x <= b; x += step) {
    s.push_back(static_cast<std::uint16_t>(x));
  }
  return s;
}

Set join(Set a, const Set& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

std::vector<ForestConfig> table1_configs() {
  std::vector<ForestConfig> rows;
  rows.push_back(
      {"0-355", {range(0, 355)}, 0.6375, "\"a-b\": every COIL view from a to b (5-degree steps)"});
  rows.push_back({"0,10,20", {{0, 10, 20}}, 0.6403, ""});
  rows.push_back({"0,45,90,135,180,225,270,305,355",
                  {{0, 45, 90, 135, 180, 225, 270, 305, 355}},
                  0.6639,
                  "305 used as printed (315 would continue the 45-degree steps)"});
  rows.push_back({"0-45", {range(0, 45)}, 0.7236, ""});
  rows.push_back({"0,35,70,105,140, ... ,355",
                  {join(range(0, 350, 35), {355})},
                  0.6375,
                  "the 35-degree steps to 350, then the printed last value 355"});
  rows.push_back({"0,90,180,270,355", {{0, 90, 180, 270, 355}}, 0.6375, ""});
  rows.push_back({"{0-45},{325-355}", {range(0, 45), range(325, 355)}, 0.6931, ""});
  rows.push_back({"{0,15,30},{90,140}", {{0, 15, 30}, {90, 140}}, 0.7486, ""});
  rows.push_back({"{0-85},{90-175},{180-265},{270-355}",
                  {range(0, 85), range(90, 175), range(180, 265), range(270, 355)},
                  0.7431,
                  ""});
  rows.push_back({"{0-30},{85-95},{170-205},{265-275}",
                  {range(0, 30), range(85, 95), range(170, 205), range(265, 275)},
                  0.7347,
                  ""});
  rows.push_back({"{0,35},{70,105}, ... , {315,355}",
                  {{0, 35}, {70, 105}, {140, 175}, {210, 245}, {315, 355}},
                  0.7917,
                  "5 trees: the first 4 pairs of the 35-degree steps, then the printed last "
                  "pair {315,355} (280 is left out to keep 5 trees)"});
  ForestConfig ten{"{0},{35},{70},{105},{140}, ... ,{355}",
                   {},
                   0.7722,
                   "10 trees: {0},{35},...,{280} (the first 9 of the 35-degree steps), then "
                   "the printed last {355}"};
  for (int a = 0; a <= 280; a += 35) {
    ten.trees.push_back({static_cast<std::uint16_t>(a)});
  }
  ten.trees.push_back({355});
  rows.push_back(std::move(ten));
  return rows;
}

ForestConfig every_config(std::uint16_t step) {
  ForestConfig c;
  c.label = "every " + std::to_string(step) + " degrees";
  c.trees.push_back(range(0, 359, step));
  return c;
}

std::string angles_text(const std::vector<std::vector<std::uint16_t>>& trees) {
  std::ostringstream out;
  for (std::size_t t = 0; t < trees.size(); ++t) {
    out << (t ? "," : "") << (trees.size() > 1 ? "{" : "");
    for (std::size_t i = 0; i < trees[t].size(); ++i) {
      out << (i ? "," : "") << trees[t][i];
    }
    out << (trees.size() > 1 ? "}" : "");
  }
  return out.str();
}

}  // namespace lfr::tools
