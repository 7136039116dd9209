# Engine modules, bottom to top (../shared/docs/architecture.md). Each is its own library target.
add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(data)
add_subdirectory(augment)
add_subdirectory(solver)
add_subdirectory(eval)
