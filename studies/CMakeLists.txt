# crane::studies: runs on the plant with the controller in lockstep, one set
# of metrics, the paper's experiments, the campaign, batches (shards, merges).
add_library(crane_studies STATIC lockstep.cc run_metrics.cc hydraulic_analysis.cc virtual_campaign.cc self_calibration.cc campaign_evaluation.cc
            experiments.cc adaptation_loop.cc batch.cc batch_merge.cc batch_tables.cc row_metrics.cc sensitivity.cc spec.cc
            statistics.cc linear_loop.cc stability.cc shard.cc sweep.cc)
add_library(crane::studies ALIAS crane_studies)
target_include_directories(crane_studies PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_studies PUBLIC crane::sim crane::controller crane::scenario nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt yaml-cpp Threads::Threads $<BUILD_INTERFACE:crane_warnings>)
