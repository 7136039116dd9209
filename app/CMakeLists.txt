add_subdirectory(scr)
if(SCR_BUILD_GUI)
  add_subdirectory(studio)
endif()
