# lfr hil: the soak scenario shortened (a few thousand frames; ./lfr.sh bench runs its
# 100,000), in simulated time, with its faults: every frame accounted for, no counter going
# backwards, the resident memory within the scenario's bound after the warm-up, a sample of
# the counters about a hundred times over the run.
#   -DLFR=<lfr> -DMODELS=<models folder> -DSCENARIOS=<scenarios folder> -DWORK=<dir>
#   -DFRAMES=<frames> [-DEMULATOR=...]
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${MODELS}/duck/duck.obj")
file(REMOVE_RECURSE "${WORK}/report")
file(MAKE_DIRECTORY "${WORK}")
lfr_run(run hil --scenario "${SCENARIOS}/soak.toml" --models "${MODELS}" --cache "${WORK}/cache"
        --frames ${FRAMES} --report "${WORK}/report" --json)
lfr_expect_json_keys("lfr hil" "${run}" frames_triggered conserved monotonic rss_mb_warm
                     rss_mb_end queue_high_water_warm queue_high_water pass)
lfr_expect_json_true("lfr hil soak" "${run}" conserved monotonic pass)
string(JSON triggered GET "${run}" frames_triggered)
string(JSON not_sent GET "${run}" not_sent)
# The first disconnect (20-22 s) falls inside runs of 700 frames or more.
if(NOT triggered EQUAL FRAMES OR (FRAMES GREATER_EQUAL 700 AND NOT not_sent GREATER 0))
  message(FATAL_ERROR "lfr hil soak: ${FRAMES} triggers and some not sent expected:\n${run}")
endif()
file(STRINGS "${WORK}/report/samples.jsonl" samples)
list(LENGTH samples sample_count)
if(sample_count LESS 50 OR sample_count GREATER 102)
  message(FATAL_ERROR "samples.jsonl: ${sample_count} samples for ${FRAMES} frames")
endif()
