# One folder per area; each registers its GoogleTest cases with CTest labels
# (unit, sil, pil, closed_loop, fault, spec).
add_subdirectory(spec)
add_subdirectory(sensors)
add_subdirectory(firmware)
add_subdirectory(controller)
