// engine/batch, torch-free: finding the scenes of a root or a list, the plan and its checks, a task's status,
// the overall ETA, the Slurm script, sbatch's and squeue's output, and the collect step over a bench folder
// whose scenes are done, failed, missing or corrupt.
#include <gtest/gtest.h>

#include <fstream>

#include "batch/collect.h"
#include "batch/process.h"
#include "batch/scene_status.h"
#include "batch/scenes_plan.h"
#include "batch/slurm.h"
#include "common/test_support.h"
#include "core/error.h"
#include "eval/report.h"

namespace scr {
namespace {

void touch(const fs::path& p, const std::string& text = "sequence1\n") {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::vector<std::string> names(const std::vector<SceneEntry>& s) {
  std::vector<std::string> n;
  for (const SceneEntry& e : s) n.push_back(e.name);
  return n;
}

TEST(batch, scenes_of_a_root_nested_and_of_a_list) {
  test::TempDir dir;
  const fs::path root = dir.path() / "root";
  touch(root / "chess" / "TrainSplit.txt");
  touch(root / "chess" / "TestSplit.txt");
  touch(root / "apt1" / "kitchen" / "TestSplit.txt");           // 12-Scenes: two levels down
  fs::create_directories(root / "apt1" / "living" / "seq-01");  // no splits: still a scene (its task says so)
  fs::create_directories(root / "apt1" / "living" / "seq-01" / "deeper" / "seq-02");  // not below a scene
  touch(root / ".hidden" / "x" / "TrainSplit.txt");                                   // hidden folders are skipped
  touch(root / "notes" / "readme.txt", "hello");                                      // not a scene
  touch(root / "apt2" / "bed" / "split.txt");            // 12-Scenes' own layout (split.txt, info.txt, data/)
  touch(root / "tum" / "fr1_desk" / "groundtruth.txt");  // TUM RGB-D
  const std::vector<SceneEntry> found = find_scenes(root);
  EXPECT_EQ(names(found),
            (std::vector<std::string>{"apt1-kitchen", "apt1-living", "apt2-bed", "chess", "tum-fr1_desk"}));
  EXPECT_TRUE(found[3].dir.is_absolute());
  EXPECT_EQ(found[3].dir, fs::absolute(root / "chess"));

  // A root that is a scene itself.
  EXPECT_EQ(names(find_scenes(root / "chess")), std::vector<std::string>{"chess"});

  // A list: relative to its folder, comments, blank lines, CRLF; a missing folder stays (its task fails).
  const fs::path list = dir.path() / "scenes.txt";
  touch(list, "# my buildings\r\nroot/chess\r\n\r\n  " + (root / "apt1" / "kitchen").string() + "  \nmissing/hall\n");
  const std::vector<SceneEntry> listed = find_scenes(list);
  EXPECT_EQ(names(listed), (std::vector<std::string>{"chess", "kitchen", "hall"}));
  EXPECT_EQ(listed[0].dir, fs::absolute(root / "chess"));
  EXPECT_EQ(listed[2].dir, fs::absolute(dir.path() / "missing" / "hall"));

  // Errors name the root or the list.
  const fs::path empty = dir.path() / "empty";
  fs::create_directories(empty / "notes");
  EXPECT_NE(test::error_of([&] { find_scenes(empty); }).find(empty.string() + ": no scene found"), std::string::npos);
  EXPECT_NE(test::error_of([&] { find_scenes(dir.path() / "nope"); }).find("no such folder or list file"),
            std::string::npos);
  touch(list, "root/chess\nother/chess\n");
  const std::string dup = test::error_of([&] { find_scenes(list); });
  EXPECT_NE(dup.find("two scenes are named 'chess'"), std::string::npos) << dup;
  touch(list, "# nothing\n");
  EXPECT_NE(test::error_of([&] { find_scenes(list); }).find("names no scene"), std::string::npos);
}

ScenesPlan sample_plan(const fs::path& root) {
  ScenesPlan p;
  p.source = root;
  p.scenes = {{"a", root / "a"}, {"b", root / "b"}};
  p.train = Json{{"max_steps", 3}, {"width", 0.25}};
  p.scene.cache_dir = "/tmp/cache";
  p.eval_frames = 4;
  p.eval_seed = 7;
  return p;
}

TEST(batch, plan_round_trip_and_a_changed_plan_is_refused) {
  test::TempDir dir;
  const fs::path out = dir.path() / "out";
  const ScenesPlan p = sample_plan(dir.path());
  EXPECT_NE(test::error_of([&] { load_plan(out); }).find("holds no plan.json"), std::string::npos);
  save_plan(out, p, false);
  const ScenesPlan back = load_plan(out);
  EXPECT_EQ(back.to_json(), p.to_json());
  EXPECT_EQ(back.scenes[1].name, "b");
  EXPECT_EQ(back.eval_seed, 7u);
  EXPECT_EQ(back.find("b"), std::optional<size_t>(1));
  EXPECT_FALSE(back.find("c"));
  save_plan(out, p, false);  // the same plan again: fine

  ScenesPlan changed = p;
  changed.train["max_steps"] = 5;
  changed.eval_frames = 0;
  const std::string e = test::error_of([&] { save_plan(out, changed, false); });
  EXPECT_NE(e.find("holds the results of another plan"), std::string::npos) << e;
  EXPECT_NE(e.find("train.max_steps: 5 here, 3 in"), std::string::npos) << e;
  EXPECT_NE(e.find("eval.frames: 0 here, 4 in"), std::string::npos) << e;
  EXPECT_EQ(load_plan(out).train["max_steps"], 3);  // unchanged
  // Another cache folder changes no result: accepted.
  ScenesPlan cache = p;
  cache.scene.cache_dir = "/elsewhere";
  save_plan(out, cache, false);
  EXPECT_EQ(load_plan(out).scene.cache_dir, "/elsewhere");
  save_plan(out, changed, true);  // --force
  EXPECT_EQ(load_plan(out).train["max_steps"], 5);

  Json bad = p.to_json();
  bad["scenes"][0].erase("dir");
  EXPECT_NE(test::error_of([&] { ScenesPlan::from_json(bad, "plan.json"); }).find("plan.json: scenes[0]: key 'dir'"),
            std::string::npos);
  EXPECT_EQ(scene_outputs(out, "a").eval, out / "scenes" / "a" / "eval");
}

TEST(batch, status_and_overall_eta) {
  test::TempDir dir;
  const fs::path f = dir.path() / "s" / "status.json";
  EXPECT_FALSE(read_scene_status(f));
  SceneStatus s;
  s.scene = "a";
  s.state = "failed";
  s.message = "a/TrainSplit.txt: split file not found";
  s.train_s = 12.5;
  s.slurm_task = "7_1";
  s.started = utc_now_iso();
  write_scene_status(f, s);
  const auto back = read_scene_status(f);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->state, "failed");
  EXPECT_EQ(back->message, s.message);
  EXPECT_DOUBLE_EQ(back->train_s, 12.5);
  EXPECT_TRUE(std::isnan(back->eval_s));
  EXPECT_EQ(back->slurm_task, "7_1");
  EXPECT_EQ(s.started.size(), 20u);  // 2024-05-01T12:34:56Z
  touch(f, "{\"state\": \"half\"}");
  EXPECT_NE(test::error_of([&] { read_scene_status(f); }).find(f.string() + ": key 'state'"), std::string::npos);

  // No scene done yet: each scene to come takes as long as this one's projected total.
  EXPECT_DOUBLE_EQ(scenes_eta_s(2, 100, 50, {}), 50 + 2 * 150);
  // Then the mean of the scenes done.
  EXPECT_DOUBLE_EQ(scenes_eta_s(2, 100, 50, {200, 400}), 50 + 2 * 300);
  EXPECT_DOUBLE_EQ(scenes_eta_s(0, 100, 50, {200}), 50);
  EXPECT_TRUE(std::isnan(scenes_eta_s(1, 10, std::nan(""), {})));
}

TEST(batch, slurm_script_runs_the_local_task_command) {
  SlurmOptions o;
  o.partition = "gpu";
  o.time = "1-02:00:00";
  o.cpus_per_task = 4;
  o.mem = "16G";
  o.gpus = 1;
  o.max_parallel = 3;
  o.sbatch_args = {"--account=proj", "--exclusive"};
  const fs::path out = "/data/bench";
  const std::string s = slurm_array_script(o, out, {"chess", "fire", "heads"}, "/opt/scr/bin/scr");
  for (const char* line :
       {"#!/bin/bash\n", "\n#SBATCH --array=0-2%3\n", "\n#SBATCH --output=/data/bench/slurm/logs/task-%A_%a.log\n",
        "\n#SBATCH --cpus-per-task=4\n", "\n#SBATCH --mem=16G\n", "\n#SBATCH --time=1-02:00:00\n",
        "\n#SBATCH --partition=gpu\n", "\n#SBATCH --gres=gpu:1\n", "\n#SBATCH --account=proj\n",
        "\n#SBATCH --exclusive\n", "\n#SBATCH --job-name=scr-bench\n", "#   task 1: fire\n",
        "\nexec '/opt/scr/bin/scr' bench scenes --out '/data/bench' --task-index \"${SLURM_ARRAY_TASK_ID}\"\n"})
    EXPECT_NE(s.find(line), std::string::npos) << line << " in:\n" << s;
  // The #SBATCH lines come before the first command (sbatch stops reading them there).
  EXPECT_LT(s.rfind("#SBATCH"), s.find("\nset -eu"));
  // The command of task 1 is the one a local run uses for it.
  EXPECT_EQ(scene_task_command("/opt/scr/bin/scr", out, "1"),
            "'/opt/scr/bin/scr' bench scenes --out '/data/bench' --task-index 1");
  // Without the optional options their lines are absent.
  const std::string plain = slurm_array_script(SlurmOptions(), out, {"a"}, "/s");
  for (const char* opt : {"--mem", "--time", "--partition", "--gres"})
    EXPECT_EQ(plain.find(opt), std::string::npos) << opt;
  EXPECT_NE(plain.find("--array=0-0\n"), std::string::npos);

  // What cannot go on an #SBATCH line is an error naming the option.
  auto bad = [&](auto change, const std::string& field) {
    SlurmOptions b;
    change(b);
    const std::string e = test::error_of([&] { b.check(); });
    EXPECT_NE(e.find("option " + field), std::string::npos) << field << ": " << e;
  };
  bad([](SlurmOptions& b) { b.time = "1 hour"; }, "time");
  bad([](SlurmOptions& b) { b.mem = "8 GB"; }, "mem");
  bad([](SlurmOptions& b) { b.partition = "a b"; }, "partition");
  bad([](SlurmOptions& b) { b.job_name = ""; }, "job_name");
  bad([](SlurmOptions& b) { b.sbatch_args = {"--x\n#SBATCH --y"}; }, "sbatch_args");
  bad([](SlurmOptions& b) { b.sbatch_args = {"account=x"}; }, "sbatch_args");
  bad([](SlurmOptions& b) { b.cpus_per_task = 0; }, "cpus_per_task");
  EXPECT_NE(test::error_of([&] { slurm_array_script(o, "/data/my bench", {"a"}, "/s"); }).find("/data/my bench"),
            std::string::npos);
  EXPECT_NE(test::error_of([&] { slurm_array_script(o, "relative", {"a"}, "/s"); }).find("absolute"),
            std::string::npos);

  // A config file: the keys, then flags over it; unknown keys are errors.
  SlurmOptions c;
  c.merge_json(Json{{"partition", "long"}, {"gpus", 2}, {"sbatch_args", {"--qos=low"}}}, "slurm.json");
  EXPECT_EQ(c.partition, "long");
  EXPECT_EQ(c.gpus, 2);
  EXPECT_EQ(c.sbatch_args, std::vector<std::string>{"--qos=low"});
  EXPECT_NE(test::error_of([&] {
              c.merge_json(Json{{"gpu", 1}}, "slurm.json");
            }).find("slurm.json: unknown key 'gpu'"),
            std::string::npos);
  EXPECT_NE(test::error_of([&] {
              c.merge_json(Json{{"gpus", "two"}}, "slurm.json");
            }).find("key 'gpus'"),
            std::string::npos);
}

TEST(batch, sbatch_and_squeue_output) {
  EXPECT_EQ(parse_sbatch_output("123\n"), "123");
  EXPECT_EQ(parse_sbatch_output("45;cluster2"), "45");
  EXPECT_NE(test::error_of([] { parse_sbatch_output("Submitted batch job 3"); }).find("sbatch"), std::string::npos);
  const auto tasks = parse_squeue_output("7_0|RUNNING|vm\n7_1|RUNNING|vm\n\n7_[2-3]|PENDING|(Resources)\n");
  ASSERT_EQ(tasks.size(), 3u);
  EXPECT_EQ(tasks[0].task, "7_0");
  EXPECT_EQ(tasks[2].state, "PENDING");
  EXPECT_EQ(tasks[2].reason, "(Resources)");
  EXPECT_EQ(describe_task_states(tasks), "2 RUNNING, 1 PENDING");
  EXPECT_EQ(describe_task_states({}), "none in the queue");
  EXPECT_NE(test::error_of([] { parse_squeue_output("7_0 RUNNING\n"); }).find("squeue output line 1"),
            std::string::npos);
}

TEST(batch, process_quoting_and_path) {
  const std::string odd = "it's a \"test\" $HOME `x`";
  const CommandResult r = run_command("printf %s " + shell_quote(odd));
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.output, odd);
  EXPECT_EQ(run_command("exit 3").status, 3);
  EXPECT_TRUE(find_on_path("sh"));
  EXPECT_FALSE(find_on_path("no-such-program-scr-test"));
  EXPECT_TRUE(fs::exists(self_executable()));
}

// `n` frames, `within` of them 1 cm off, the rest 1 m.
std::vector<FrameEvaluation> frames(int n, int within) {
  std::vector<FrameEvaluation> f;
  for (int i = 0; i < n; ++i) {
    Rigid3 est;
    est.translation = {i < within ? 0.01 : 1.0, 0, 0};
    f.push_back(evaluate_frame("seq-01/frame-00000" + std::to_string(i), true, est, Rigid3(), 100, 1));
  }
  return f;
}

void write_eval(const fs::path& dir, int n, int within) {
  write_frames_csv(dir / "frames.csv", frames(n, within));
  Json j = summary_to_json(summarize_poses("x", frames(n, within)));
  CoordinateAccuracy c;
  c.thresholds_m = {0.05, 0.10};
  c.compared = c.predicted = c.ground_truth = 100;
  c.within = {10, 20};
  c.error_sum_within = {0.2, 1.0};
  c.error_sum = 30;
  j["coordinates"] = coordinate_accuracy_to_json(c);
  save_json_file(dir / "summary.json", j);
  touch(dir / "figure3_rotation.png", "png");
  touch(dir / "figure3_translation.png", "png");
}

TEST(batch, collect_names_failed_missing_and_corrupt_scenes_and_keeps_the_others) {
  test::TempDir dir;
  const fs::path out = dir.path() / "out";
  ScenesPlan p;
  p.source = dir.path();
  for (const char* n : {"done", "failed", "running", "never", "corrupt", "also", "stopped"})
    p.scenes.push_back({n, dir.path() / n});
  save_plan(out, p, false);
  write_eval(scene_outputs(out, "done").eval, 4, 2);
  SceneStatus st;
  st.scene = "done";
  st.state = "done";
  st.train_s = 90;
  st.eval_s = 3;
  write_scene_status(scene_outputs(out, "done").status, st);
  st.scene = "failed";
  st.state = "failed";
  st.message = "/x/failed/TestSplit.txt: split file not found";
  write_scene_status(scene_outputs(out, "failed").status, st);
  st.scene = "running";
  st.state = "running";
  st.message = "";
  st.host = "node7";
  st.slurm_task = "12_2";
  st.started = "2024-01-01T00:00:00Z";
  write_scene_status(scene_outputs(out, "running").status, st);
  write_eval(scene_outputs(out, "corrupt").eval, 4, 4);
  touch(scene_outputs(out, "corrupt").eval / "frames.csv", "frame,success\n1,2\n");
  write_eval(scene_outputs(out, "also").eval, 2, 2);
  st = SceneStatus();
  st.scene = "stopped";
  st.state = "stopped";
  st.message = "stopped at step 250 of 3000; the next run resumes its checkpoint";
  write_scene_status(scene_outputs(out, "stopped").status, st);

  const ScenesTable t = collect_scenes(load_plan(out), out);
  ASSERT_EQ(t.rows.size(), 7u);
  EXPECT_EQ(t.rows[0].state, SceneState::kDone);
  EXPECT_DOUBLE_EQ(t.rows[0].train_s, 90);
  EXPECT_EQ(t.rows[0].figure3_rotation, "scenes/done/eval/figure3_rotation.png");
  EXPECT_EQ(t.rows[1].state, SceneState::kFailed);
  EXPECT_EQ(t.rows[1].message, "/x/failed/TestSplit.txt: split file not found");
  EXPECT_EQ(t.rows[2].state, SceneState::kMissing);
  EXPECT_NE(t.rows[2].message.find("started on node7 at 2024-01-01T00:00:00Z (Slurm task 12_2)"), std::string::npos)
      << t.rows[2].message;
  EXPECT_EQ(t.rows[3].state, SceneState::kMissing);
  EXPECT_NE(t.rows[3].message.find("did not run"), std::string::npos);
  EXPECT_EQ(t.rows[4].state, SceneState::kFailed);
  EXPECT_NE(t.rows[4].message.find("corrupt output: " + (scene_outputs(out, "corrupt").eval / "frames.csv").string()),
            std::string::npos)
      << t.rows[4].message;
  EXPECT_EQ(t.rows[5].state, SceneState::kDone);
  EXPECT_EQ(t.rows[6].state, SceneState::kMissing);  // interrupted, not broken
  EXPECT_EQ(t.rows[6].message, "stopped before it finished: " + st.message);
  EXPECT_EQ(t.done, 2);
  EXPECT_EQ(t.complete.frames, 6);
  EXPECT_EQ(t.complete.within, 4);
  EXPECT_NEAR(t.average_within_share, (0.5 + 1.0) / 2, 1e-12);

  const std::vector<fs::path> files = write_scenes_table(out, t);
  ASSERT_EQ(files.size(), 3u);
  const std::string md = read_file_text(out / "table.md");
  for (const char* n : {"failed", "running", "never", "corrupt"})
    EXPECT_NE(md.find(std::string("- ") + n + ": "), std::string::npos) << n << "\n" << md;
  EXPECT_EQ(load_json_file(out / "table.json")["scenes"].size(), 7u);
}

}  // namespace
}  // namespace scr
