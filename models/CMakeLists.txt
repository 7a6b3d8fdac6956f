# The physical world: spec loader, plant, sensors, actuators, simavr board.
add_subdirectory(spec)
add_subdirectory(sensors)
