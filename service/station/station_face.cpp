// station_face.cpp: the station's part of the advancing face: moved corridors, anchors, advances.
#include "service/station/station.hpp"

#include <algorithm>
#include <cmath>

namespace gyrorts::service {

const target_region& catalogue::configured_region(const target_config& t) const {
  const auto it = configured.find(t.id);
  return it != configured.end() ? it->second : t.region;
}

void station::restore(const setup_record& last) {
  // The next set-up starts from the last one, not from the configured guess.
  config_.approx_northing = last.northing;
  config_.approx_easting = last.easting;
  config_.approx_height = last.height;
  std::lock_guard lock(face_mutex_);
  last_setup_ = last;
  const auto cat = items();
  // An anchor is taken back only for the corridor it was made for: a corridor edited in the
  // configuration since is anchored again at the next set-up.
  for (auto& [id, anchor] : anchors_of(last))
    if (const auto* t = cat->target(id); t && same_region(t->region, anchor.reference))
      anchors_[id] = anchor;
}

void station::replace_catalogue(std::shared_ptr<const catalogue> items, bool reanchor) {
  std::optional<setup_record> restamped;
  if (reanchor) {
    std::lock_guard lock(face_mutex_);
    anchors_.clear();
    if (last_setup_) {
      for (const auto& t : items->targets)
        anchors_[t.id] = corridor_anchor{t.region, last_setup_->northing, last_setup_->easting,
                                         items->configured_region(t)};
      // Stored at once with the current set-up (a later copy of it), not only at the next one.
      last_setup_->face_json = with_corridors(last_setup_->face_json, anchors_);
      restamped = last_setup_;
    }
  }
  {
    std::lock_guard lock(view_mutex_);
    items_ = std::move(items);
    if (restamped && view_.setup && view_.setup->id == restamped->id)
      view_.setup->face_json = restamped->face_json;
  }
  if (restamped && sinks_.on_setup) sinks_.on_setup(*restamped);
}

target_config station::placed(const target_config& target) const {
  if (target.region.follows != "station") return target;
  std::lock_guard lock(face_mutex_);
  const auto it = anchors_.find(target.id);
  if (it == anchors_.end() || !last_setup_ || !same_region(it->second.reference, target.region))
    return target;
  target_config out = target;
  out.region = moved_region(it->second, last_setup_->northing, last_setup_->easting);
  if (out.expected_northing) {
    *out.expected_northing += out.region.from_northing - target.region.from_northing;
    *out.expected_easting += out.region.from_easting - target.region.from_easting;
  }
  return out;
}

std::vector<corridor_view> station::corridors() const {
  const auto cat = items();
  std::vector<corridor_view> out;
  for (const auto& t : cat->targets) {
    corridor_view v;
    v.target = t.id;
    v.anchor.reference = t.region;
    v.current = t.region;
    {
      std::lock_guard lock(face_mutex_);
      const auto it = anchors_.find(t.id);
      if (t.region.follows == "station" && it != anchors_.end() && last_setup_ &&
          same_region(it->second.reference, t.region)) {
        v.anchored = true;
        v.anchor = it->second;
        v.offset_northing = last_setup_->northing - it->second.northing;
        v.offset_easting = last_setup_->easting - it->second.easting;
      }
    }
    if (v.anchored) v.current = placed(t).region;
    out.push_back(std::move(v));
  }
  return out;
}

std::string station::face_at_setup(const setup_record& record) {
  const auto cat = items();
  nlohmann::json face = nlohmann::json::object();
  std::lock_guard lock(face_mutex_);
  // The face line: the corridor of the station's first target (as given; moving it does not turn
  // it).
  const target_config* first = nullptr;
  for (const auto& id : config_.targets)
    if ((first = cat->target(id))) break;
  if (!first && !cat->targets.empty()) first = &cat->targets.front();
  if (last_setup_ && first)
    face["advance"] = advance_to_json(
        split_displacement(*last_setup_, record, face_azimuth(first->region), moved_since_setup_));
  moved_since_setup_ = false;
  // Corridors given since the last set-up (or never anchored) are anchored at this one.
  for (const auto& t : cat->targets) {
    const auto it = anchors_.find(t.id);
    if (it == anchors_.end() || !same_region(it->second.reference, t.region))
      anchors_[t.id] =
          corridor_anchor{t.region, record.northing, record.easting, cat->configured_region(t)};
  }
  face["corridors"] = anchors_to_json(anchors_);
  last_setup_ = record;
  last_setup_->face_json = face.dump();  // as stored (a PUT stores a later copy of it)
  return last_setup_->face_json;
}

}  // namespace gyrorts::service
