# The physical world: spec loader, sensors, plant, simavr board.
add_subdirectory(spec)
add_subdirectory(sensors)
add_subdirectory(plant)
add_subdirectory(board)
