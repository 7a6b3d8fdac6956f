# Robustness campaigns (label closed_loop: each run is a MIL or PIL run of
# the seed's committed design).
get_property(_seed_elf GLOBAL PROPERTY upright_pil_seed_elf)
upright_gtest(campaign_tests LABEL closed_loop TIMEOUT 300 SOURCES test_campaign.cpp
  LIBRARIES upright_campaign upright_spec
  DEFINITIONS UPRIGHT_SEED_SPEC="${PROJECT_SOURCE_DIR}/models/seed-robot.yaml" UPRIGHT_EXE="$<TARGET_FILE:upright>"
              UPRIGHT_SEED_FIRMWARE="${_seed_elf}")
add_dependencies(campaign_tests upright upright_pil_seed_firmware)
