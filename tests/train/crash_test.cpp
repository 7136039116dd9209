// Crash safety of `scr train` itself (the built binary, $SCR_BUILD_DIR/bin/scr): killed with SIGKILL at random
// points, during steps and during checkpoint writes, and resumed, it always resumes from one consistent
// checkpoint set and ends with the same weights, bit for bit, as an uninterrupted run of the same seed (one
// LibTorch thread, one loader thread, fp32: the schedule is deterministic); SIGTERM checkpoints as Ctrl-C does;
// the model folder admits one writer and a new run into it needs --force. Touches tensors to compare weights.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <functional>
#include <random>
#include <sstream>
#include <thread>

#include "common/test_support.h"
#include "core/json_io.h"
#include "net/model_impl.h"
#include "train/checkpoint_set.h"

extern char** environ;

namespace scr {
namespace {

using Clock = std::chrono::steady_clock;

fs::path scr_binary() { return test::build_dir() / "bin" / "scr"; }

// `scr ARGS...` with its stdout and stderr into `log`; returns its PID.
pid_t spawn_scr(const std::vector<std::string>& args, const fs::path& log) {
  const std::string binary = scr_binary().string();
  std::vector<std::string> all = {binary};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, binary.c_str(), &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  EXPECT_EQ(rc, 0) << binary;
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// checkpoint.json's step; -1 without one.
int64_t committed_step(const fs::path& out) {
  const auto m = training::read_checkpoint_manifest(out);
  return m ? m->step : -1;
}

// Whether `out` holds a write in progress (or what a killed one left): a set folder checkpoint.json does not
// name, or a temporary file.
bool write_in_progress(const fs::path& out) {
  std::string committed;
  if (const auto m = training::read_checkpoint_manifest(out)) committed = m->set;
  std::error_code ec;
  for (auto it = fs::directory_iterator(out, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!temporary_base(name).empty()) return true;
    if (name.rfind("checkpoint-", 0) == 0 && name != committed) return true;
  }
  return false;
}

// Polls `done` every `every` until it holds or `limit` passes; false on the limit.
bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds limit,
                std::chrono::microseconds every = std::chrono::microseconds(2000)) {
  const auto end = Clock::now() + limit;
  while (!done()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(every);
  }
  return true;
}

// The step rows of metrics.jsonl (not the validation rows): step -> loss.
std::vector<std::pair<int64_t, double>> step_rows(const fs::path& out) {
  std::vector<std::pair<int64_t, double>> rows;
  std::istringstream in(read_file_text(out / "metrics.jsonl"));
  for (std::string line; std::getline(in, line);) {
    const Json j = Json::parse(line);
    if (j.contains("loss")) rows.emplace_back(j.at("step").get<int64_t>(), j.at("loss").get<double>());
  }
  return rows;
}

// The tiny deterministic run: one LibTorch and one loader thread, fp32, a checkpoint and a log row every step.
fs::path write_config(const fs::path& dir, int steps, int checkpoint_every) {
  const fs::path file = dir / ("config-" + std::to_string(steps) + "-" + std::to_string(checkpoint_every) + ".json");
  save_json_file(file, Json{{"width", 0.25},
                            {"levels", 7},
                            {"input_width", 64},
                            {"input_height", 48},
                            {"batch_size", 4},
                            {"max_steps", steps},
                            {"warmup_steps", 10},
                            {"replicas", 1},
                            {"workers", 1},
                            {"torch_threads", 1},
                            {"precision", "fp32"},
                            {"device", "cpu"},
                            {"checkpoint_every", checkpoint_every},
                            {"log_every", 1},
                            {"validate_every", 0},
                            {"validation_frames", 2},
                            {"seed", 5}});
  return file;
}

}  // namespace

TEST(train_crash, sigkill_at_random_points_resumes_a_consistent_set_and_ends_with_the_same_weights) {
  ASSERT_TRUE(fs::exists(scr_binary())) << scr_binary();
  test::TempDir dir;
  const fs::path scene = test::small_synthetic_scene("room", 64, 48, 8, 4, 12);
  constexpr int kSteps = 40, kKills = 8;
  const fs::path config = write_config(dir.path(), kSteps, 1);
  auto train = [&](const fs::path& out) {
    return std::vector<std::string>{"train", "--preset",   "cpu-table1", "--scene",       scene.string(),
                                    "--out", out.string(), "--config",   config.string(), "--resume"};
  };
  const fs::path reference = dir.path() / "reference", out = dir.path() / "killed";
  const int ref_status = wait_for(spawn_scr(train(reference), dir.path() / "reference.log"));
  ASSERT_TRUE(WIFEXITED(ref_status) && WEXITSTATUS(ref_status) == 0) << read_file_text(dir.path() / "reference.log");

  std::mt19937 rng(18);
  int64_t committed = -1;
  int in_writes = 0;
  std::string story;
  for (int i = 0; i < kKills; ++i) {
    const fs::path log = dir.path() / ("run-" + std::to_string(i) + ".log");
    const pid_t pid = spawn_scr(train(out), log);
    // Once this run has committed 1-4 checkpoints of its own (it trains), a kill: in turn after a random pause
    // (anywhere), as soon as a checkpoint write is seen in progress, and a moment after one has finished (in a
    // step).
    const int64_t target = committed + std::uniform_int_distribution<int>(1, 4)(rng);
    bool exited = false;
    const bool trained = wait_until(
        [&] {
          int status;
          exited = ::waitpid(pid, &status, WNOHANG) == pid;
          return exited || committed_step(out) >= target;
        },
        std::chrono::milliseconds(60000));
    ASSERT_FALSE(exited) << "run " << i << " ended before it was killed:\n" << read_file_text(log);
    ASSERT_TRUE(trained) << "run " << i << " committed no checkpoint in 60 s:\n" << read_file_text(log);
    const char mode = "rws"[i % 3];
    const auto poll = std::chrono::microseconds(100);
    if (mode == 'r') {
      std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 300)(rng)));
    } else if (mode == 'w') {
      wait_until([&] { return write_in_progress(out); }, std::chrono::milliseconds(2000), poll);
    } else {
      wait_until([&] { return !write_in_progress(out); }, std::chrono::milliseconds(2000), poll);
      std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 30)(rng)));
    }
    ::kill(pid, SIGKILL);
    const int status = wait_for(pid);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "run " << i << ":\n" << read_file_text(log);
    const bool torn = write_in_progress(out);
    in_writes += torn;

    // What the kill left: one committed set, consistent, past the last one, readable as a model.
    const auto m = training::read_checkpoint_manifest(out);
    ASSERT_TRUE(m.has_value()) << "run " << i;
    EXPECT_GT(m->step, committed) << "run " << i;
    EXPECT_NO_THROW(training::verify_checkpoint_set(out, *m)) << "run " << i;
    EXPECT_EQ(load_json_file(out / m->set / "train_state.json").at("step"), Json(m->step)) << "run " << i;
    EXPECT_NO_THROW(Model::load(out / m->set, "cpu")) << "run " << i;
    EXPECT_NO_THROW(Model::load(out, "cpu")) << "run " << i;  // the folder itself, as scr eval reads it
    // This run started where the last kill left the folder: fresh, or from the set committed then.
    const std::string text = read_file_text(log);
    if (committed < 0)
      EXPECT_NE(text.find("starting a new run"), std::string::npos) << text;
    else
      EXPECT_NE(text.find("resumed from " + out.string() + "/checkpoint-" + std::to_string(committed) + " at step " +
                          std::to_string(committed)),
                std::string::npos)
          << text;
    story += std::string(" ") + mode + ":" + std::to_string(m->step) + (torn ? "(torn)" : "");
    committed = m->step;
  }
  // The last run goes to the end, from the last kill's set.
  const fs::path last_log = dir.path() / "last.log";
  const int last_status = wait_for(spawn_scr(train(out), last_log));
  const std::string last = read_file_text(last_log);
  ASSERT_TRUE(WIFEXITED(last_status) && WEXITSTATUS(last_status) == 0) << last;
  EXPECT_NE(last.find("at step " + std::to_string(committed)), std::string::npos) << last;
  EXPECT_NE(last.find("trained " + std::to_string(kSteps) + " steps"), std::string::npos) << last;
  EXPECT_FALSE(write_in_progress(out)) << "leftovers after the run";
  std::printf(
      "kill test: %d SIGKILLs, %d of them left a checkpoint write unfinished (torn); each kill aimed at r: a random"
      " point, w: a write in progress, s: a step, with the step committed after it:%s\n",
      kKills, in_writes, story.c_str());
  EXPECT_GE(in_writes, 1) << "no kill landed in a checkpoint write: the test did not test what it says";

  // The same weights as the uninterrupted run, bit for bit, and the same log: each step once, the same losses.
  const Model a = Model::load(reference, "cpu"), b = Model::load(out, "cpu");
  auto pa = a.impl()->net->named_parameters(), pb = b.impl()->net->named_parameters();
  auto ba = a.impl()->net->named_buffers(), bb = b.impl()->net->named_buffers();
  ASSERT_EQ(pa.size(), pb.size());
  ASSERT_EQ(ba.size(), bb.size());
  int differ = 0;
  double largest = 0;
  for (size_t i = 0; i < pa.size(); ++i)
    if (!torch::equal(pa[i].value(), pb[i].value())) {
      ++differ;
      largest = std::max(largest, (pa[i].value() - pb[i].value()).abs().max().item<double>());
    }
  for (size_t i = 0; i < ba.size(); ++i) differ += !torch::equal(ba[i].value(), bb[i].value());
  std::printf("kill test: %d of %zu tensors differ from the uninterrupted run's (largest difference %.3g)\n", differ,
              pa.size() + ba.size(), largest);
  EXPECT_EQ(differ, 0);
  const auto ref_rows = step_rows(reference), rows = step_rows(out);
  ASSERT_EQ(rows.size(), static_cast<size_t>(kSteps));
  ASSERT_EQ(ref_rows.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].first, static_cast<int64_t>(i + 1));
    EXPECT_EQ(rows[i].second, ref_rows[i].second) << "loss at step " << rows[i].first;
  }
}

// SIGTERM (what schedulers and `docker stop` send) writes a checkpoint and ends as Ctrl-C does (exit 128 +
// the signal); while the run writes its folder a second `scr train` into it is refused naming the run's PID;
// and a new run into the folder the stop left needs --force.
TEST(train_crash, sigterm_checkpoints_and_the_folder_admits_one_writer) {
  ASSERT_TRUE(fs::exists(scr_binary())) << scr_binary();
  test::TempDir dir;
  const fs::path scene = test::small_synthetic_scene("room", 64, 48, 8, 4, 12);
  const fs::path config = write_config(dir.path(), 100000, 100000);  // no checkpoint but the stop's
  const fs::path out = dir.path() / "model";
  std::vector<std::string> args = {"train", "--preset",   "cpu-table1", "--scene",      scene.string(),
                                   "--out", out.string(), "--config",   config.string()};
  const fs::path log = dir.path() / "run.log";
  const pid_t pid = spawn_scr(args, log);
  auto logged_rows = [&] {  // rows in metrics.jsonl so far
    std::error_code ec;
    if (!fs::exists(out / "metrics.jsonl", ec)) return 0L;
    const std::string rows = read_file_text(out / "metrics.jsonl");
    return static_cast<long>(std::count(rows.begin(), rows.end(), '\n'));
  };
  ASSERT_TRUE(wait_until([&] { return logged_rows() >= 3; }, std::chrono::milliseconds(60000))) << read_file_text(log);

  std::vector<std::string> second = args;
  second.push_back("--resume");
  const int second_status = wait_for(spawn_scr(second, dir.path() / "second.log"));
  const std::string second_text = read_file_text(dir.path() / "second.log");
  EXPECT_TRUE(WIFEXITED(second_status) && WEXITSTATUS(second_status) == 1) << second_text;
  EXPECT_NE(second_text.find("PID " + std::to_string(pid)), std::string::npos) << second_text;

  ::kill(pid, SIGTERM);
  const int status = wait_for(pid);
  const std::string text = read_file_text(log);
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << text;
  EXPECT_NE(text.find("terminated (SIGTERM): writing a checkpoint"), std::string::npos) << text;
  const auto m = training::read_checkpoint_manifest(out);
  ASSERT_TRUE(m.has_value()) << text;
  EXPECT_GE(m->step, 3);
  EXPECT_NO_THROW(training::verify_checkpoint_set(out, *m));
  EXPECT_NE(text.find("stopped at step " + std::to_string(m->step)), std::string::npos) << text;

  const int fresh_status = wait_for(spawn_scr(args, dir.path() / "fresh.log"));
  const std::string fresh = read_file_text(dir.path() / "fresh.log");
  EXPECT_TRUE(WIFEXITED(fresh_status) && WEXITSTATUS(fresh_status) == 1) << fresh;
  EXPECT_NE(fresh.find("--force"), std::string::npos) << fresh;
  EXPECT_EQ(committed_step(out), m->step);  // refused: the folder as it was
}

}  // namespace scr
