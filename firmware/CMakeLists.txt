gw_add_subdirectories()
