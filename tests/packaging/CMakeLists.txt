# Packaging: the installed programs run outside the build and source trees; the ImGui backend check at configure
# time and scripts/install-deps.sh's repair of a system that left /usr/share/doc out.
add_test(NAME packaging.installed_programs_run_from_the_prefix
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install-test
                 -DGUI=$<TARGET_EXISTS:scr-studio> -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
add_test(NAME packaging.missing_imgui_backends_are_named_with_the_fix
         COMMAND ${CMAKE_COMMAND} -DMODULES=${PROJECT_SOURCE_DIR}/cmake -DWORK=${CMAKE_CURRENT_BINARY_DIR}/imgui-test
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/imgui_backends_test.cmake)
add_test(NAME packaging.install_deps_reinstalls_imgui_without_its_backends
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_deps_test.sh ${PROJECT_SOURCE_DIR}/scripts/install-deps.sh
                 ${CMAKE_CURRENT_BINARY_DIR}/install-deps-test)
