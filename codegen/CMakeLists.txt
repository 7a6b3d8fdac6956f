# The `upright` command and the libraries behind it.
add_subdirectory(controller)
add_subdirectory(cli)
