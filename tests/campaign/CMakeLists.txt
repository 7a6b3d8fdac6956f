# Robustness campaigns (label closed_loop: each run is a MIL run).
upright_gtest(campaign_tests LABEL closed_loop TIMEOUT 300 SOURCES test_campaign.cpp
  LIBRARIES upright_campaign upright_spec
  DEFINITIONS UPRIGHT_SEED_SPEC="${PROJECT_SOURCE_DIR}/models/seed-robot.yaml" UPRIGHT_EXE="$<TARGET_FILE:upright>")
add_dependencies(campaign_tests upright)
