#include "lfr/recog/database/object_database.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace lfr::recog {
namespace {

bool valid_name(const std::string& name) noexcept {
  return !name.empty() && name.size() < kObjectNameCapacity &&
         std::all_of(name.begin(), name.end(),
                     [](char c) { return static_cast<unsigned char>(c) >= 0x20 && c != 0x7F; });
}

bool finite(const glm::vec3& v) noexcept {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool valid_object(const DatabaseObject& o) noexcept {
  return valid_name(o.name) && std::isfinite(o.radius) && o.radius > 0.0f && o.radius < 1000.0f &&
         finite(o.centre);
}

// A rotation: orthonormal columns and determinant +1, to what floats stored in a file keep.
bool is_rotation(const glm::mat3& r) noexcept {
  constexpr float kTolerance = 1e-3f;
  for (int i = 0; i < 3; ++i) {
    if (!finite(r[i])) {
      return false;
    }
    for (int j = 0; j < 3; ++j) {
      const float expected = i == j ? 1.0f : 0.0f;
      if (std::fabs(glm::dot(r[i], r[j]) - expected) > kTolerance) {
        return false;
      }
    }
  }
  return glm::dot(glm::cross(r[0], r[1]), r[2]) > 0.0f;
}

bool valid_view(const DatabaseView& v, std::span<const DatabaseObject> objects) noexcept {
  if (v.class_id >= objects.size() || !is_rotation(v.pose.rotation) ||
      !finite(v.pose.translation) || !v.k.valid() || !std::isfinite(v.k.cx) ||
      !std::isfinite(v.k.cy) || !std::isfinite(v.k.fx) || !std::isfinite(v.k.fy)) {
    return false;
  }
  const DatabaseObject& o = objects[v.class_id];
  const glm::vec3 centre = v.pose.rotation * o.centre + v.pose.translation;
  return centre.z > o.radius;  // the whole object in front of the camera
}

bool feature_in_view(const TrainingFeature& f, const DatabaseView& v) noexcept {
  const Keypoint& k = f.keypoint;
  return k.x >= -0.5f && k.y >= -0.5f && k.x <= static_cast<float>(v.k.width) - 0.5f &&
         k.y <= static_cast<float>(v.k.height) - 0.5f;
}

}  // namespace

expected<ObjectDatabase, Error> ObjectDatabase::create(std::vector<DatabaseObject> objects,
                                                       std::vector<DatabaseView> views,
                                                       std::span<const TrainingFeature> features) {
  if (objects.empty() || objects.size() > 0xFFFF || views.empty() ||
      !std::all_of(objects.begin(), objects.end(), valid_object)) {
    return unexpected(Error::invalid_input);
  }
  std::set<std::string_view> names;
  for (const DatabaseObject& o : objects) {
    if (!names.insert(o.name).second) {
      return unexpected(Error::invalid_input);
    }
  }
  if (!std::all_of(views.begin(), views.end(),
                   [&](const DatabaseView& v) { return valid_view(v, objects); })) {
    return unexpected(Error::invalid_input);
  }
  std::stable_sort(views.begin(), views.end(), [](const DatabaseView& a, const DatabaseView& b) {
    return a.class_id < b.class_id || (a.class_id == b.class_id && a.view_id < b.view_id);
  });
  for (std::size_t i = 1; i < views.size(); ++i) {
    if (views[i].class_id == views[i - 1].class_id && views[i].view_id == views[i - 1].view_id) {
      return unexpected(Error::invalid_input);
    }
  }
  ObjectDatabase db;
  db.objects_ = std::move(objects);
  db.views_ = std::move(views);
  db.class_begin_.assign(db.objects_.size() + 1, db.views_.size());
  for (std::size_t i = db.views_.size(); i-- > 0;) {
    db.class_begin_[db.views_[i].class_id] = i;
  }
  for (std::size_t c = db.objects_.size(); c-- > 0;) {  // classes without views: empty runs
    db.class_begin_[c] = std::min(db.class_begin_[c], db.class_begin_[c + 1]);
  }
  std::vector<ViewExtent> extents;
  extents.reserve(db.views_.size());
  for (const DatabaseView& v : db.views_) {
    extents.push_back(
        {v.class_id, v.view_id, static_cast<float>(v.k.width), static_cast<float>(v.k.height)});
  }
  for (const TrainingFeature& f : features) {
    const std::size_t v = db.find_view(f.class_id, f.view_id);
    if (v == db.views_.size() || !feature_in_view(f, db.views_[v]) || f.yaw != 0) {
      return unexpected(Error::invalid_input);
    }
  }
  if (!features.empty()) {
    auto descriptors = DescriptorDatabase::build(features, extents);
    if (!descriptors) {
      return unexpected(descriptors.error());
    }
    db.descriptors_ = std::move(*descriptors);
    db.has_descriptors_ = true;
  }
  return db;
}

std::array<std::size_t, 2> ObjectDatabase::class_views(std::uint16_t class_id) const noexcept {
  if (class_id >= objects_.size()) {
    return {views_.size(), views_.size()};
  }
  return {class_begin_[class_id], class_begin_[class_id + 1U]};
}

std::size_t ObjectDatabase::find_view(std::uint16_t class_id,
                                      std::uint16_t view_id) const noexcept {
  const auto [first, last] = class_views(class_id);
  const auto begin = views_.begin() + static_cast<std::ptrdiff_t>(first);
  const auto end = views_.begin() + static_cast<std::ptrdiff_t>(last);
  const auto it = std::lower_bound(
      begin, end, view_id, [](const DatabaseView& v, std::uint16_t id) { return v.view_id < id; });
  return it != end && it->view_id == view_id ? static_cast<std::size_t>(it - views_.begin())
                                             : views_.size();
}

int ObjectDatabase::find_object(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    if (objects_[i].name == name) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace lfr::recog
