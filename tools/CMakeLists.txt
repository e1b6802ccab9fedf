add_subdirectory(dafctl)
