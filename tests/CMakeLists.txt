# One folder per area; each registers its GoogleTest cases with CTest labels
# (unit, sil, pil, closed_loop, fault, spec).
add_subdirectory(spec)
add_subdirectory(sensors)
add_subdirectory(firmware)
add_subdirectory(controller)
add_subdirectory(tuner)
add_subdirectory(fixedpoint)
add_subdirectory(board)
add_subdirectory(plant)
add_subdirectory(build)
add_subdirectory(flash)
add_subdirectory(verify)
add_subdirectory(pil)
