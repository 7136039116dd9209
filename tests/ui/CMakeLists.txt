# The Studio's worker classes (ui/work/latest_worker.h: plain C++ threads, no GUI), tested without the GUI so that
# the sanitizer and ThreadSanitizer builds (scripts/sanitize.sh, scripts/tsan.sh) run them too.
scr_add_test(test_ui_workers SOURCES latest_worker_test.cpp DEPS Threads::Threads)
target_include_directories(test_ui_workers PRIVATE ${PROJECT_SOURCE_DIR}/ui)
