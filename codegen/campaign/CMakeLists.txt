# Robustness campaigns: seeded draws of the robot and its trials, each run
# judged against the spec's requirements, results one file a run, sharded
# over a pool of processes on this machine.
add_library(upright_campaign src/campaign_run.cpp src/campaign.cpp)
target_include_directories(upright_campaign PUBLIC include)
target_link_libraries(upright_campaign PUBLIC upright_spec upright_controller upright_verify PRIVATE upright_board upright_faults fmt::fmt)
