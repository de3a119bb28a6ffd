// Writing a constraint set as the JSON of constraints.h (parse_constraints reads it back to
// the same set).

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "framefield/warp2d/constraints.h"

namespace framefield {
namespace {

using Json = nlohmann::json;

Json vec_json(const Vec2& v) {
  return Json::array({v.x(), v.y()});
}

Json points_json(const std::vector<Vec2>& pts) {
  Json a = Json::array();
  for (const Vec2& p : pts) a.push_back(vec_json(p));
  return a;
}

Json rows_json(const Mat2& M) {
  return Json::array({Json::array({M(0, 0), M(0, 1)}), Json::array({M(1, 0), M(1, 1)})});
}

}  // namespace

std::string constraints_to_json(const ConstraintSet& set) {
  nlohmann::ordered_json root;
  root["version"] = 1;
  root["border"] = set.border == ConstraintSet::Border::fixed      ? "fixed"
                   : set.border == ConstraintSet::Border::identity ? "identity"
                                                                   : "free";
  // Top-level pins: the shortest prefix of set.pins after which the items' pins
  // (in item order, without those already listed) give back the rest in order,
  // so that parsing the output reproduces set.pins exactly.
  std::vector<Vec2> item_pins;
  for (const ConstraintItem& item : set.items)
    for (const Vec2& q : item.pins)
      if (std::find(item_pins.begin(), item_pins.end(), q) == item_pins.end())
        item_pins.push_back(q);
  std::vector<Vec2> top = set.pins;
  for (size_t k = 0; k <= set.pins.size(); ++k) {
    const std::vector<Vec2> prefix(set.pins.begin(), set.pins.begin() + k);
    std::vector<Vec2> rest;
    for (const Vec2& q : item_pins)
      if (std::find(prefix.begin(), prefix.end(), q) == prefix.end()) rest.push_back(q);
    if (std::equal(rest.begin(), rest.end(), set.pins.begin() + k, set.pins.end())) {
      top = prefix;
      break;
    }
  }
  if (!top.empty()) root["pins"] = points_json(top);
  root["constraints"] = nlohmann::ordered_json::array();
  for (const ConstraintItem& item : set.items) {
    nlohmann::ordered_json j;
    switch (item.where.kind) {
      case ConstraintRegion::Kind::disk:
        j["point"] = vec_json(item.where.points.at(0));
        j["radius"] = item.where.radius;
        break;
      case ConstraintRegion::Kind::polygon:
        j["polygon"] = points_json(item.where.points);
        break;
      case ConstraintRegion::Kind::stroke:
        j["stroke"] = points_json(item.where.points);
        j["width"] = item.where.width;
        break;
    }
    switch (item.form) {
      case ConstraintItem::Form::stretch:
        j["stretch"] = rows_json(item.stretch);
        break;
      case ConstraintItem::Form::frame:
        j["frame"] = rows_json(item.frame.transpose());
        break;
      case ConstraintItem::Form::scale:
        j["scale"] = vec_json(item.scale);
        if (item.angle_deg != 0.0) j["angle_deg"] = item.angle_deg;
        if (item.shear != 0.0) j["shear"] = item.shear;
        if (item.has_scale_end) j["scale_end"] = vec_json(item.scale_end);
        break;
    }
    if (!item.pins.empty()) j["pins"] = points_json(item.pins);
    root["constraints"].push_back(std::move(j));
  }
  return root.dump(2) + "\n";
}

}  // namespace framefield
