# The `upright` command and the libraries behind it.
add_subdirectory(cli)
