# Dear ImGui's GLFW and OpenGL3 backends. Debian's libimgui-dev ships them only as example sources under
# /usr/share/doc/libimgui-dev/examples/backends, and minimal images (Docker's debian, slim and cloud images) tell
# dpkg to leave /usr/share/doc out (a path-exclude in /etc/dpkg/dpkg.cfg.d/): then the package is installed but
# the folder is not there. scripts/install-deps.sh puts it back; configure says what is missing and how to fix it.
set(SCR_IMGUI_BACKEND_DEFAULT_DIR /usr/share/doc/libimgui-dev/examples/backends)
set(SCR_IMGUI_BACKEND_SOURCES imgui_impl_glfw.cpp imgui_impl_opengl3.cpp)

# scr_imgui_backends_missing(DIR OUT): OUT = the backend sources DIR lacks (empty when it has them all).
function(scr_imgui_backends_missing dir out)
  set(missing "")
  foreach(f ${SCR_IMGUI_BACKEND_SOURCES})
    if(NOT EXISTS "${dir}/${f}")
      list(APPEND missing ${f})
    endif()
  endforeach()
  set(${out} "${missing}" PARENT_SCOPE)
endfunction()

# scr_require_imgui_backends(DIR): a configure error that names what is missing and the ways to fix it.
function(scr_require_imgui_backends dir)
  scr_imgui_backends_missing("${dir}" missing)
  if(NOT missing)
    return()
  endif()
  string(REPLACE ";" ", " missing "${missing}")
  set(why "")
  if(dir STREQUAL SCR_IMGUI_BACKEND_DEFAULT_DIR)
    file(GLOB dpkg_cfg /etc/dpkg/dpkg.cfg.d/*)
    set(excluding "")
    foreach(cfg ${dpkg_cfg})
      file(STRINGS "${cfg}" lines REGEX "^[ \t]*path-exclude.*/usr/share/doc")
      if(lines)
        list(APPEND excluding "${cfg}")
      endif()
    endforeach()
    if(excluding)
      string(REPLACE ";" ", " excluding "${excluding}")
      string(CONCAT why " This system's dpkg leaves /usr/share/doc out (path-exclude in ${excluding}), so "
             "installing libimgui-dev did not put them there.")
    elseif(NOT EXISTS /usr/share/doc/libimgui-dev)
      set(why " Is libimgui-dev installed? (dpkg -s libimgui-dev)")
    endif()
  endif()
  set(where "in that folder")
  if(NOT dir STREQUAL SCR_IMGUI_BACKEND_DEFAULT_DIR)
    set(where "under ${SCR_IMGUI_BACKEND_DEFAULT_DIR}")
  endif()
  string(CONCAT text
         "Dear ImGui's GLFW / OpenGL3 backend sources are missing: ${dir} has no ${missing}. Debian's libimgui-dev "
         "ships them only ${where}.${why}\n"
         "Fix it with one of:\n"
         "  scripts/install-deps.sh    (as root or with sudo: reinstalls libimgui-dev with that folder kept)\n"
         "  apt-get install --reinstall -o 'Dpkg::Options::=--path-include=/usr/share/doc/libimgui-dev/*' libimgui-dev\n"
         "  -DIMGUI_BACKEND_DIR=<folder with imgui_impl_glfw.cpp, imgui_impl_opengl3.cpp of the installed ImGui>\n"
         "  -DSCR_BUILD_GUI=OFF         (scr only, without scr-studio)")
  message(FATAL_ERROR "${text}")
endfunction()
