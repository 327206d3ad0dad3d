# Host tools: the `wipe` command line. They may use the standard library freely.
add_subdirectory(wipe)
