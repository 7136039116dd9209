# Engine modules, bottom to top (docs/architecture.md). Each is its own library target.
add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(data)
add_subdirectory(augment)
add_subdirectory(solver)
add_subdirectory(export)
add_subdirectory(eval)
# net and train build their torch-free parts (model.json, train options, checkpoint sets) without LibTorch too.
add_subdirectory(net)
if(SCR_WITH_TORCH)
  add_subdirectory(reloc)
endif()
add_subdirectory(train)
# batch: the scenes bench's plan, status, table and Slurm (torch-free), and one scene's task (train + evaluate).
add_subdirectory(batch)
