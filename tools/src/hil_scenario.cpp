#include "hil_scenario.hpp"

#include <algorithm>

#include "onboard/toml_section.hpp"

namespace lfr::tools {
namespace {

using recog::detail::Section;

// [a, b] pairs of numbers, e.g. disconnects = [[2.0, 4.0]].
bool pair_of(const toml::node& e, double& a, double& b) {
  const toml::array* p = e.as_array();
  if (p == nullptr || p->size() != 2) {
    return false;
  }
  const auto x = (*p)[0].value<double>();
  const auto y = (*p)[1].value<double>();
  if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y)) {
    return false;
  }
  a = *x;
  b = *y;
  return true;
}

bool six_of(const toml::node& e, std::array<double, 6>& out) {
  const toml::array* p = e.as_array();
  if (p == nullptr || p->size() != 6) {
    return false;
  }
  for (std::size_t i = 0; i < 6; ++i) {
    const auto v = (*p)[i].value<double>();
    if (!v || !std::isfinite(*v) || std::abs(*v) > 1e4) {
      return false;
    }
    out[i] = *v;
  }
  return out[2] > 0.0;  // in front of the camera
}

void read_segment(Section& s, TrajectorySegment& seg) {
  for (const std::string_view key : {"object", "from_s", "to_s", "start", "end"}) {
    s.require(key);
  }
  s.text("object", seg.object);
  s.number("from_s", 0.0, 1e7, seg.from_s);
  s.number("to_s", 0.0, 1e7, seg.to_s);
  s.array("start", 6, "numbers: x, y, z > 0 (m), rotation vector (deg)",
          [&](const toml::node&) { return true; });
  s.array("end", 6, "numbers: x, y, z > 0 (m), rotation vector (deg)",
          [&](const toml::node&) { return true; });
  s.finish();
}

void read_objects(Section& objects, Scenario& sc) {
  objects.require("models");
  const auto names = [](std::vector<std::string>& out) {
    return [&out](const toml::node& e) {
      const auto v = e.value_exact<std::string>();
      if (v && !v->empty()) {
        out.push_back(*v);
      }
      return v && !v->empty();
    };
  };
  objects.array("models", 64, "model names", names(sc.models));
  objects.array("symmetric", 64, "model names", names(sc.symmetric));
  objects.integer("cameras", 12, 10242, sc.cameras);
  objects.integer("resolution", 16, 1024, sc.resolution);
  objects.integer("views", 1, 10242, sc.views);
  objects.finish();
}

void read_faults(Section& faults, HilFaults& f) {
  faults.number("packet_loss", 0.0, 0.5, f.packet_loss);
  faults.number("frame_loss", 0.0, 0.99, f.frame_loss);
  faults.number("trigger_loss", 0.0, 0.99, f.trigger_loss);
  faults.array("disconnects", 1000, "[from_s, to_s] pairs", [&](const toml::node& e) {
    TimeInterval d;
    const bool ok = pair_of(e, d.from_s, d.to_s);
    f.disconnects.push_back(d);
    return ok;
  });
  faults.array("timestamp_jumps", 1000, "[at_s, by_s] pairs", [&](const toml::node& e) {
    TimestampJump j;
    const bool ok = pair_of(e, j.at_s, j.by_s) && std::abs(j.by_s) <= 3600.0;
    f.timestamp_jumps.push_back(j);
    return ok;
  });
  faults.integer("busy_threads", 0, 64, f.busy_threads);
  faults.number("busy_from_s", 0.0, 1e9, f.busy.from_s);
  faults.number("busy_to_s", 0.0, 1e9, f.busy.to_s);
  faults.finish();
}

void read_thresholds(Section& thresholds, HilThresholds& t, bool& conserved) {
  const auto optional_number = [&](std::string_view key, double lo, double hi,
                                   std::optional<double>& out) {
    double v = NAN;
    thresholds.number(key, lo, hi, v);
    if (!std::isnan(v)) {
      out = v;
    }
  };
  optional_number("class_accuracy", 0.0, 1.0, t.class_accuracy);
  optional_number("add_01d", 0.0, 1.0, t.add_01d);
  optional_number("ms_p99", 0.0, 1e6, t.ms_p99);
  optional_number("resume_within_s", 0.0, 1e6, t.resume_within_s);
  optional_number("rss_growth_mb", 0.0, 1e6, t.rss_growth_mb);
  std::int64_t misses = -1;
  thresholds.integer("deadline_misses", 0, INT64_MAX, misses);
  if (misses >= 0) {
    t.deadline_misses = static_cast<std::uint64_t>(misses);
  }
  thresholds.boolean("conserved", conserved);
  thresholds.finish();
}

std::string check(const Scenario& sc, std::string_view source) {
  const std::string where = std::string(source) + ": ";
  for (std::size_t i = 0; i < sc.trajectory.size(); ++i) {
    const TrajectorySegment& a = sc.trajectory[i];
    if (std::find(sc.models.begin(), sc.models.end(), a.object) == sc.models.end()) {
      return where + "trajectory " + std::to_string(i + 1) + ": object '" + a.object +
             "' is not one of objects.models";
    }
    if (a.to_s <= a.from_s) {
      return where + "trajectory " + std::to_string(i + 1) + ": to_s must be after from_s";
    }
    for (std::size_t j = 0; j < i; ++j) {
      const TrajectorySegment& b = sc.trajectory[j];
      if (a.from_s < b.to_s && b.from_s < a.to_s) {
        return where + "trajectory " + std::to_string(j + 1) + " and " + std::to_string(i + 1) +
               " overlap (one object in view at a time)";
      }
    }
  }
  for (const TimeInterval& d : sc.faults.disconnects) {
    if (d.to_s <= d.from_s || d.from_s < 0.0) {
      return where + "faults.disconnects: each [from_s, to_s] with 0 <= from_s < to_s";
    }
  }
  if (sc.faults.busy.to_s < sc.faults.busy.from_s) {
    return where + "faults: busy_to_s before busy_from_s";
  }
  if (sc.gige && sc.faults.frame_loss > 0.0) {
    return where + "faults.frame_loss is for transport \"direct\"; over \"gige\" the network " +
           "loses packets (packet_loss)";
  }
  if (sc.tof_usb && (!sc.gige || !sc.depth)) {
    return where + "camera.tof = \"usb\" needs camera.transport = \"gige\" and depth = true";
  }
  if (sc.tof_usb && (sc.camera.width < 32 || sc.camera.height < 32 ||
                     sc.camera.width / 2 > 0xffff || sc.camera.height / 2 > 0xffff)) {
    return where + "camera.tof = \"usb\": the colour image must be 32x32 or larger";
  }
  if (!sc.gige && sc.faults.packet_loss > 0.0) {
    return where + "faults.packet_loss needs camera.transport = \"gige\"";
  }
  return {};
}

}  // namespace

expected<Scenario, std::string> parse_scenario(std::string_view text, std::string_view source) {
  auto doc = recog::detail::parse_toml(text, source);
  if (!doc) {
    return unexpected(doc.error());
  }
  Scenario sc;
  std::string error;
  Section root(&*doc, "", source, error);
  root.require("name");
  root.require("objects");
  root.require("camera");
  root.text("name", sc.name);
  root.number("duration_s", 0.01, 1e7, sc.duration_s);
  root.integer("seed", 0, INT64_MAX, sc.seed);
  root.number("repeat_s", 0.0, 1e7, sc.repeat_s);
  std::size_t mode = sc.realtime ? 0 : 1;
  root.choice("mode", {"realtime", "simulated"}, mode);
  sc.realtime = mode == 0;

  Section objects = root.sub("objects");
  read_objects(objects, sc);
  Section camera = root.sub("camera");
  camera.boolean("depth", sc.depth);
  camera.boolean("noise", sc.noise);
  std::size_t transport = sc.gige ? 1 : 0;
  camera.choice("transport", {"direct", "gige"}, transport);
  sc.gige = transport == 1;
  std::size_t tof = sc.tof_usb ? 1 : 0;
  camera.choice("tof", {"rig", "usb"}, tof);
  sc.tof_usb = tof == 1;
  double baseline = sc.tof_baseline_m;
  camera.number("tof_baseline_m", -1.0, 1.0, baseline);
  sc.tof_baseline_m = static_cast<float>(baseline);
  recog::detail::read_camera(camera, sc.camera);
  Section pipeline = root.sub("pipeline");
  recog::detail::read_pipeline(pipeline, sc.pipeline);
  Section recogniser = root.sub("recogniser");
  recog::detail::read_recogniser(recogniser, sc.recogniser);

  // [[trajectory]]: an array of tables, each read as a section of its own.
  root.array("trajectory", 1000, "tables", [&](const toml::node& e) {
    const toml::table* t = e.as_table();
    if (t == nullptr) {
      return false;
    }
    TrajectorySegment seg;
    Section s(t, "trajectory", source, error);
    read_segment(s, seg);
    const toml::node* start = t->get("start");
    const toml::node* end = t->get("end");
    if (error.empty() && (start == nullptr || !six_of(*start, seg.start) || end == nullptr ||
                          !six_of(*end, seg.end))) {
      error = std::string(source) + ":" + std::to_string(e.source().begin.line) +
              ": trajectory: start and end are [x, y, z > 0, rx, ry, rz]";
    }
    sc.trajectory.push_back(seg);
    return true;
  });

  Section faults = root.sub("faults");
  read_faults(faults, sc.faults);
  Section thresholds = root.sub("thresholds");
  bool conserved = true;
  read_thresholds(thresholds, sc.thresholds, conserved);
  root.finish();
  if (!error.empty()) {
    return unexpected(error);
  }
  if (!conserved) {
    return unexpected(std::string(source) +
                      ": thresholds.conserved: every frame is always accounted for (true)");
  }
  sc.pipeline.max_width = sc.camera.width;
  sc.pipeline.max_height = sc.camera.height;
  sc.recogniser.max_width = sc.camera.width;
  sc.recogniser.max_height = sc.camera.height;
  if (const std::string problem = check(sc, source); !problem.empty()) {
    return unexpected(problem);
  }
  return sc;
}

expected<Scenario, std::string> load_scenario(const std::string& path) {
  auto text = recog::detail::read_text(path);
  if (!text) {
    return unexpected(text.error());
  }
  return parse_scenario(*text, path);
}

lf::Intrinsics tof_camera(const Scenario& sc) noexcept {
  // Half the size, the same field of view: pixel centres (x + 0.5) scale by one half.
  const lf::Intrinsics& c = sc.camera;
  return lf::Intrinsics{
      c.fx / 2.0f, c.fy / 2.0f, (c.cx + 0.5f) / 2.0f - 0.5f, (c.cy + 0.5f) / 2.0f - 0.5f,
      c.width / 2, c.height / 2};
}

}  // namespace lfr::tools
