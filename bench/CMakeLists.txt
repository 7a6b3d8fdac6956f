# Benchmarks that print ratios measured side by side in one run.
add_subdirectory(plant)
add_subdirectory(codegen)
add_subdirectory(pil)
add_subdirectory(tune)
