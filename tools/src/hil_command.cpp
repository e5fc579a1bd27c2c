// lfr hil: runs a hardware-in-the-loop scenario through the onboard pipeline and says whether
// it met its thresholds (exit 0), missed one (1), or could not run (1, with the reason).
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "eval_objects.hpp"
#include "hil_report.hpp"
#include "hil_run.hpp"
#include "hil_scenario.hpp"
#include "umockdev_preload.hpp"

namespace lfr::tools {
namespace {

struct HilArgs {
  std::string scenario;
  std::vector<std::string> models{"../shared/data/models"};
  std::string cache;
  bool realtime = false;
  bool simulated = false;
  std::uint64_t frames = 0;
  bool verbose = false;
  bool json = false;
  bool check = false;
  std::string report;
};

nlohmann::ordered_json summary_json(const HilRun& run, const Scenario& sc, bool realtime) {
  const HilSummary& s = run.summary;
  nlohmann::ordered_json dropped = nlohmann::ordered_json::object();
  for (const auto& [reason, n] : s.dropped) {
    dropped[reason] = n;
  }
  nlohmann::ordered_json levels = nlohmann::ordered_json::object();
  for (const auto& [level, n] : s.levels) {
    levels[level] = n;
  }
  nlohmann::ordered_json j = {
      {"scenario", sc.name},      {"mode", realtime ? "realtime" : "simulated"},
      {"objects", run.names},     {"frames_triggered", s.frames_triggered},
      {"not_sent", s.not_sent},   {"frames_received", s.frames_received},
      {"processed", s.processed}, {"dropped", dropped},
      {"conserved", s.conserved}, {"deadline_misses", s.deadline_misses},
      {"degraded", s.degraded},   {"cut_short", s.cut_short},
      {"levels", levels},         {"class_accuracy", s.class_accuracy},
      {"add_01d", s.add_01d},     {"empty_correct", s.empty_correct},
      {"ms_p50", s.ms_p50},       {"ms_p99", s.ms_p99},
      {"ms_max", s.ms_max}};
  j["resume_s"] = s.resume_s ? nlohmann::ordered_json(*s.resume_s) : nlohmann::ordered_json();
  j["queue_high_water"] = s.queue_high_water;
  j["queue_high_water_warm"] = s.queue_high_water_warm;
  j["monotonic"] = s.monotonic;
  j["rss_mb_warm"] = s.rss_mb_warm;
  j["rss_mb_end"] = s.rss_mb_end;
  if (s.gige) {
    j["gige"] = {{"missing_packets", s.gige->missing_packets},
                 {"resend_requests", s.gige->resend_requests},
                 {"resent_packets", s.gige->resent_packets},
                 {"reconnects", s.gige->reconnects},
                 {"trigger_mismatches", s.gige->trigger_mismatches}};
  }
  if (s.tof) {
    j["tof"] = {{"sent", s.tof->sent},
                {"received", s.tof->received},
                {"dropped", s.tof->dropped},
                {"pairs", s.tof->pairs},
                {"pairs_by_time", s.tof->pairs_by_time},
                {"colour_unpaired", s.tof->colour_unpaired},
                {"depth_unpaired", s.tof->depth_unpaired},
                {"pairs_dropped", s.tof->pairs_dropped}};
  }
  j["wall_s"] = s.wall_s;
  j["thread_setup"] = run.thread_setup;
  j["failed"] = run.failed;
  j["pass"] = run.failed.empty();
  return j;
}

void print_frame(const HilFrame& f, const HilRun& run) {
  const std::string truth =
      f.truth_class >= 0 ? run.names[static_cast<std::size_t>(f.truth_class)] : "-";
  if (!f.result) {
    std::printf("frame %u t=%.3f s %s: %s\n", f.sequence, f.t_s, truth.c_str(), f.fate.c_str());
    return;
  }
  const recog::PipelineResult& r = *f.result;
  const std::string answer = r.recognition.status == recog::RecognitionStatus::no_match
                                 ? "nothing"
                                 : run.names[r.recognition.class_id];
  const recog::RecognitionTimes& ms = r.recognition.ms;
  std::printf(
      "frame %u t=%.3f s %s: %s %s, %s (%s), ADD %.3f d, %.1f ms (find %.1f, prestage %.1f, sift "
      "%.1f, initialise %.1f, refine %.1f)%s%s\n",
      f.sequence, f.t_s, truth.c_str(), std::string(recog::name(r.degradation)).c_str(),
      std::string(recog::name(r.recognition.status)).c_str(), answer.c_str(),
      f.class_ok ? "right" : "wrong", f.add_d, f.ms, ms.find, ms.prestage, ms.sift, ms.initialise,
      ms.refine, r.cut_short ? ", cut short" : "", r.late ? ", LATE" : "");
}

int run_hil(const HilArgs& a) {
  auto sc = load_scenario(a.scenario);
  if (!sc) {
    std::cerr << "lfr hil: " << sc.error() << '\n';
    return 1;
  }
  if (a.check) {
    std::cout << sc->name << ": " << sc->models.size() << " objects, " << sc->trajectory.size()
              << " trajectory segments, " << sc->duration_s << " s at "
              << sc->pipeline.frame_rate_hz << " fps, "
              << (sc->realtime ? "real time" : "simulated time") << ": valid\n";
    return 0;
  }
  if (sc->tof_usb && !umockdev_preloaded()) {
    if (auto rerun = rerun_with_umockdev_preload(); !rerun) {
      std::cerr << "lfr hil: camera.tof = \"usb\": " << rerun.error() << '\n';
      return 1;
    }
  }
  HilOptions o;
  o.models = a.models;
  o.cache = a.cache.empty() ? default_cache() : a.cache;
  if (a.realtime || a.simulated) {
    o.realtime = a.realtime;
  }
  if (a.frames > 0) {
    o.frames = a.frames;
  }
  const bool realtime = o.realtime.value_or(sc->realtime);
  const auto progress = [](std::uint64_t done, std::uint64_t total, const HilSummary& s) {
    std::fprintf(stderr,
                 "\rlfr hil: %llu/%llu frames, processed %llu, class %.3f, ADD-0.1d %.3f, p99 "
                 "%.1f ms, misses %llu, degraded %llu   %s",
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total),
                 static_cast<unsigned long long>(s.processed), s.class_accuracy, s.add_01d,
                 s.ms_p99, static_cast<unsigned long long>(s.deadline_misses),
                 static_cast<unsigned long long>(s.degraded), done == total ? "\n" : "");
  };
  auto run = run_scenario(*sc, o, progress);
  if (!run) {
    std::cerr << "lfr hil: " << run.error() << '\n';
    return 1;
  }
  if (a.verbose) {
    for (const HilFrame& f : run->frames) {
      print_frame(f, *run);
    }
  }
  const auto j = summary_json(*run, *sc, realtime);
  if (!a.report.empty()) {
    if (auto written = write_hil_report(a.report, *sc, o, *run, j); !written) {
      std::cerr << "lfr hil: report: " << written.error() << '\n';
      return 1;
    }
    std::cerr << "lfr hil: report in " << a.report << " (README.md there says how to read it)\n";
  }
  if (a.json) {
    std::cout << j.dump() << '\n';
  } else {
    std::cout << j.dump(2) << '\n';
  }
  for (const std::string& f : run->failed) {
    std::cerr << "lfr hil: " << sc->name << ": threshold not met: " << f << '\n';
  }
  return run->failed.empty() ? 0 : 1;
}

}  // namespace

Command add_hil_command(CLI::App& lfr) {
  auto args = std::make_shared<HilArgs>();
  CLI::App* app = lfr.add_subcommand(
      "hil", "Run a hardware-in-the-loop scenario through the onboard pipeline (scenarios/*.toml)");
  app->add_option("--scenario", args->scenario, "The scenario file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--models", args->models, "Folders holding the scenario's models")
      ->capture_default_str();
  app->add_option("--cache", args->cache, "Light-field and database cache folder");
  auto* rt = app->add_flag("--realtime", args->realtime, "Real time on the steady clock");
  auto* st = app->add_flag("--simulated-time", args->simulated,
                           "Simulated time: each frame processed before the next is released");
  rt->excludes(st);
  app->add_option("--frames", args->frames, "Frames to run instead of the scenario's duration")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100000000}));
  app->add_flag("--verbose", args->verbose, "A line per frame");
  app->add_flag("--json", args->json, "The summary as one JSON line");
  app->add_flag("--check", args->check, "Only read and check the scenario file");
  app->add_option("--report", args->report,
                  "Write a report folder: frames with the poses, latency and timeline plots");
  return {app, [args] { return run_hil(*args); }};
}

}  // namespace lfr::tools
