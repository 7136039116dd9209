# engine/batch (torch-free): scene sets, plans, statuses, the Slurm script and squeue, the collect step.
scr_add_test(batch_tests SOURCES batch_test.cpp DEPS scr::batch scr_test_common)
if(SCR_WITH_TORCH)
  # `scr bench scenes` itself on tiny synthetic scenes: the local run, resuming, bad scenes, corrupt output, the
  # Slurm script, and the job array on a real one-node Slurm (scripts/slurm-local.sh; skipped with a message
  # where Slurm cannot start, unless SCR_REQUIRE_SLURM=1).
  scr_add_test(test_bench_scenes SOURCES bench_scenes_test.cpp DEPS scr::batch scr_test_common)
  target_compile_definitions(test_bench_scenes PRIVATE SCR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_bench_scenes scr)
endif()
