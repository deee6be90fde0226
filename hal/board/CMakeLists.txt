# Board support packages for the ECU image on microcontroller boards (the cross build only).
if(NOT CMAKE_CROSSCOMPILING)
  return()
endif()
add_subdirectory(mps2_an500)
