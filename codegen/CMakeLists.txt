# The `upright` command and the libraries behind it.
add_subdirectory(controller)
add_subdirectory(tuner)
add_subdirectory(fixedpoint)
add_subdirectory(avr)
add_subdirectory(verify)
add_subdirectory(cli)
