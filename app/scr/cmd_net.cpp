// Network commands: scr train, scr eval, scr bench net. Built only with LibTorch (SCR_WITH_TORCH).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <set>

#include "cli.h"
#include "core/error.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/rng.h"
#include "core/text.h"
#include "data/image_io.h"
#include "data/npy.h"
#include "data/pose_list.h"
#include "eval/report.h"
#include "net/bench.h"
#include "net/model.h"
#include "net/model_config.h"
#include "reloc/evaluation_files.h"
#include "reloc/relocalizer.h"
#include "train/run_training.h"
#include "train/training_session.h"
#include "train_args.h"

namespace scr::cli {
namespace {

// "12.3 cm", or "n/a" where the value is not finite (a mean over no pixel, a median over no frame).
std::string cm_or_na(double metres) {
  if (!std::isfinite(metres)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f cm", 100 * metres);
  return buf;
}

// SIGINT (Ctrl-C) and SIGTERM (what schedulers and `docker stop` send): the run writes a checkpoint and ends.
std::atomic<int> g_signal{0};
void on_stop_signal(int signal) { g_signal = signal; }

int cmd_train(int argc, char** argv) {
  TrainOptions cpu = TrainOptions::preset_options("cpu");
  Args args("train",
            "Train the full-frame Coordinate CNN for one scene (Adam, masked Euclidean loss, 2D + 3D augmentation).");
  args.option("scene", "DIR", "scene folder (7-Scenes, 12-Scenes, TUM RGB-D or DSAC* layout)")
      .option("out", "MODEL_DIR",
              "model folder: model.json, weights.pt, checkpoint.pt, train_state.json (the latest checkpoint set, "
              "checkpoint-STEP/, named by checkpoint.json), metrics.jsonl")
      .flag("resume",
            "continue from MODEL_DIR's checkpoint: its step, optimiser state and recorded options (length, schedule; "
            "the preset is not read; --config and flags given here override single options)")
      .flag("force",
            "a new run into a MODEL_DIR that holds a model replaces it (without --force or --resume that is an "
            "error)")
      .option("init", "MODEL_DIR",
              "start a new run from this model's weights, BatchNorm statistics and scene centre (same width and "
              "BatchNorm; the input size may differ; ignored by --resume once a checkpoint exists)")
      .flag("print-config",
            "print the training options the preset, --config and flags resolve to (JSON, as --config reads it and "
            "model.json saves it) and exit; needs no --scene or --out");
  add_train_options(args);
  args.section("scene options");
  add_scene_options(args, false);
  char note[900];
  std::snprintf(
      note, sizeof note,
      "Ctrl-C (SIGINT) or SIGTERM writes a checkpoint and exits; --resume continues (a complete run says so and "
      "trains nothing). One run at a time writes a MODEL_DIR (a second is an error naming the first's PID). cpu "
      "preset: the %s network%s at %dx%d (output stride %d), batch %d on %d thread(s), Adam %.2g with cosine "
      "decay, %.3g minutes (--minutes: the steps fitted to the measured step rate), precision %s (this CPU: %s), "
      "2D augmentation with colour jitter; --buffer-views N adds ACE's head phase in the last --head-minutes "
      "(%.3g) of the budget (docs/training.md).",
      cpu.model.architecture.c_str(), cpu.model.batch_norm ? " with BatchNorm" : "", cpu.model.input_width,
      cpu.model.input_height, output_stride_of(cpu.model.architecture), cpu.batch_size, cpu.torch_threads,
      cpu.learning_rate, cpu.minutes, cpu.precision.c_str(), resolve_precision(cpu.precision, "cpu").c_str(),
      cpu.head_minutes);
  args.note(note);
  if (!args.parse(argc, argv)) return 0;
  // A resumed run continues the options its checkpoint recorded (its steps or budget, its schedule), not the
  // preset's; --config and the flags given here override single ones.
  std::optional<TrainOptions> resumed;
  if (args.has("resume") && !args.get("out").empty()) {
    resumed = recorded_train_options(args.get("out"));
    if (resumed)
      std::fprintf(
          stderr, "resuming with the options the run in %s recorded%s%s\n", args.get("out").c_str(),
          args.has("preset") ? " (--preset is ignored: it starts new runs)" : "",
          args.has("config") ? ", --config and the flags given here over them" : ", the flags given here over them");
  }
  const TrainOptions o = train_options_from(args, resumed);
  if (args.has("print-config")) {
    std::printf("%s\n", o.to_json().dump(2).c_str());
    return 0;
  }

  if (args.get("scene").empty() || args.get("out").empty())
    throw UsageError("--scene DIR and --out MODEL_DIR are required");
  TrainRequest req;
  req.scene_dir = args.get("scene");
  req.scene = scene_options_from(args);
  req.out_dir = args.get("out");
  req.resume = args.has("resume");
  req.force = args.has("force");
  req.init_model = args.get("init");
  req.options = o;

  TrainingSession session(req);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  std::unique_ptr<ProgressBar> bar;
  const auto on_event = [&](const TrainEvent& ev) {
    char extra[160];
    switch (ev.kind) {
      case TrainEvent::Kind::kMessage:
        std::fprintf(stderr, "%s\n", ev.message.c_str());
        break;
      case TrainEvent::Kind::kStep:
        if (!bar) bar = std::make_unique<ProgressBar>("train", ev.total_steps);
        {
          char ray[32] = "";  // the ray angle term, when it is on (ray_angle_weight > 0)
          if (ev.ray_angle_px > 0) std::snprintf(ray, sizeof ray, "  ray %.2f px", ev.ray_angle_px);
          std::snprintf(extra, sizeof extra, "loss %.4f m%s  lr %.2g  epoch %.1f", ev.loss, ray, ev.learning_rate,
                        ev.epoch);
        }
        bar->set_total(ev.total_steps);  // fitted as the run goes under a time budget (--minutes)
        bar->set_rate(ev.steps_per_s);
        bar->set_elapsed(ev.elapsed_s);  // from the run's first step, not from this first logged one
        bar->update(ev.step, extra);
        break;
      case TrainEvent::Kind::kValidation:
        std::fprintf(stderr, "\n%s\n", describe_validation(ev).c_str());
        break;
      case TrainEvent::Kind::kCheckpoint:
        log_debug("checkpoint at step ", ev.step, ": ", ev.message);
        break;
      case TrainEvent::Kind::kFinished:
        if (bar) bar->finish();
        std::printf("trained %lld steps in %s; model in %s\n", static_cast<long long>(ev.step),
                    format_duration(ev.elapsed_s).c_str(), req.out_dir.c_str());
        break;
      case TrainEvent::Kind::kStopped:
        std::printf("\nstopped at step %lld of %lld; checkpoint in %s (continue with --resume)\n",
                    static_cast<long long>(ev.step), static_cast<long long>(ev.total_steps), req.out_dir.c_str());
        break;
      case TrainEvent::Kind::kFailed:
        std::fprintf(stderr, "\nscr train: error: %s\n", ev.message.c_str());
        break;
    }
  };
  bool stop_told = false;
  const auto should_stop = [&] {
    const int signal = g_signal;
    if (signal != 0 && !stop_told) {
      std::fprintf(stderr, "\n%s: writing a checkpoint (resume with --resume)\n",
                   signal == SIGTERM ? "terminated (SIGTERM)" : "interrupted");
      stop_told = true;
    }
    return signal != 0;
  };
  const TrainEvent last = run_training_to_end(session, on_event, should_stop);
  if (last.kind == TrainEvent::Kind::kStopped)
    return 128 + (g_signal != 0 ? g_signal.load() : SIGINT);  // 130 after Ctrl-C, 143 after SIGTERM
  return last.kind == TrainEvent::Kind::kFinished ? 0 : 1;
}

int cmd_eval(int argc, char** argv) {
  Args args("eval", "Localise a scene's test frames with a model (network + RANSAC/PnP) and print the paper's tables.");
  args.option("scene", "DIR", "scene folder")
      .option("model", "MODEL_DIR", "model folder made by scr train")
      .option(
          "out", "DIR",
          "write frames.csv, summary.txt/.json, poses.txt (7-Scenes pseudo-GT evaluation format) and coordinates.csv "
          "(per frame: median coordinate error, inliers of the estimate and of the ground-truth pose)")
      .option(
          "report", "DIR",
          "also write the cumulative error histograms (Figure 3) and the coordinate error histogram (Figure 4) as PNG")
      .option("poses-format", "LIST", kPosesFormatHelp, "visloc")
      .option("frames", "N", "evaluate this many test frames, evenly spaced (0 = all)", "0")
      .option("threshold-cm", "CM",
              "a frame is localised within this translation error (the table's column; the summary also gives 2, 5 "
              "and 10 cm with 2, 5 and 10 deg)",
              "5")
      .option("threshold-deg", "DEG", "and this rotation error", "5")
      .option("dump", "DIR",
              "also write each frame's predicted and ground-truth coordinates (SEQ/FRAME.pred.npy, .gt.npy, at the "
              "network's size) and SEQ/FRAME.json: the poses (world_from_cam, 4x4 row-major), errors, inliers and "
              "intrinsics (camera: the coordinates', image_camera: the original image's)")
      .option("device", "NAME", "cpu | cuda | auto", "auto")
      .option("precision", "NAME",
              "model | fp32 | bf16 | auto: the network's arithmetic; model = the one its training used (model.json), "
              "fp32 where that is bf16 and this CPU lacks it; auto = bf16 where the CPU reports bf16 support, fp32 "
              "elsewhere and on cuda",
              "model");
  add_solver_options(args);
  add_scene_options(args, false);
  if (!args.parse(argc, argv)) return 0;
  if (args.get("scene").empty() || args.get("model").empty())
    throw UsageError("--scene DIR and --model MODEL_DIR are required");
  const PoseFormats formats = pose_formats_from(args);
  Scene scene = Scene::open(args.get("scene"), scene_options_from(args));
  Model model = Model::load(args.get("model"), args.get("device"), args.get("precision"));
  EvaluationOptions eo;
  eo.solver = solver_options_from(args);
  eo.max_frames = args.get_int("frames");
  eo.thresholds.translation_m = args.get_double("threshold-cm") / 100.0;
  eo.thresholds.rotation_deg = args.get_double("threshold-deg");
  if (!(eo.thresholds.translation_m >= 0 && eo.thresholds.translation_m <= 1e4))
    throw UsageError("--threshold-cm: expected a distance in [0, 1000000] cm");
  if (!(eo.thresholds.rotation_deg >= 0 && eo.thresholds.rotation_deg <= 360))
    throw UsageError("--threshold-deg: expected an angle in [0, 360] degrees");
  eo.seed = args.get_u64("seed");
  ProgressBar bar("eval", eo.max_frames > 0 ? std::min<int64_t>(eo.max_frames, scene.frames(Split::kTest).size())
                                            : static_cast<int64_t>(scene.frames(Split::kTest).size()));
  // --dump: each frame's coordinates as it is evaluated (not kept in memory).
  EvaluatedFrameSink dump;
  const fs::path dump_dir = args.get("dump");
  if (!dump_dir.empty())
    dump = [&](const EvaluatedFrame& f, const cv::Mat& predicted, const cv::Mat& truth) {
      const FrameId id = FrameId::parse(f.pose.frame);
      const fs::path base = dump_dir / id.sequence / id.stem();
      std::error_code ec;
      fs::create_directories(base.parent_path(), ec);
      if (ec) fail(base.parent_path().string(), "cannot write (" + ec.message() + ")");
      write_npy(base.string() + ".pred.npy", predicted);
      write_npy(base.string() + ".gt.npy", truth);
      Json j = {{"frame", f.pose.frame},
                {"camera", camera_to_json(f.coords_camera)},
                {"image_camera", camera_to_json(scene.full_camera(id))},
                {"world_from_cam_gt", rigid_to_json(f.pose.world_from_cam_gt)},
                {"success", f.pose.success},
                {"rotation_error_deg", f.pose.success ? Json(f.pose.rotation_deg) : Json(nullptr)},
                {"translation_error_m", f.pose.success ? Json(f.pose.translation_m) : Json(nullptr)},
                {"inliers", f.pose.inliers},
                {"truth_inliers", f.truth_inliers},
                {"coord_median_error_m", f.coord_median_error_m}};
      if (f.pose.success) j["world_from_cam_est"] = rigid_to_json(f.pose.world_from_cam_est);
      save_json_file(base.string() + ".json", j);
    };
  EvaluationRun run = evaluate_model(
      scene, model, eo, [&](int done, int) { bar.update(done); }, {}, dump);
  bar.finish();
  if (dump) std::printf("wrote %zu frames' coordinates to %s\n", run.frames.size(), dump_dir.c_str());
  for (const std::string& w : run.warnings) std::printf("warning: %s\n", w.c_str());
  std::printf("ground truth: %s\n", scene.ground_truth().label().c_str());
  std::printf("%s", format_summary_table({run.summary}).c_str());
  std::printf("%s\n", format_reported_thresholds(run.summary).c_str());
  std::printf("pose verdicts (docs/solver.md): %d confident, %d uncertain, %d unreliable, %d without a pose\n",
              run.summary.confident, run.summary.uncertain, run.summary.unreliable,
              run.summary.frames - run.summary.solved);
  std::printf("\nscene coordinates (Table 4), %lld pixels compared:", static_cast<long long>(run.coordinates.compared));
  for (size_t k = 0; k < run.coordinates.thresholds_m.size(); ++k)
    std::printf("  within %.0f cm: %.1f %% (mean %s)", 100 * run.coordinates.thresholds_m[k],
                100 * run.coordinates.share_within(k), cm_or_na(run.coordinates.mean_error_within_m(k)).c_str());
  std::vector<double> net_ms;
  for (const auto& f : run.frames) net_ms.push_back(f.network_ms);
  std::printf("\nmedian per-frame coordinate error %s; network %.1f ms per frame, median (%s, %s)\n",
              cm_or_na(run.median_coord_error_m).c_str(), median(net_ms), model.device().c_str(),
              model.precision().c_str());
  // Is the pose limited by the search or by the coordinates? Score the ground-truth pose like a hypothesis:
  // where a pose outside the thresholds has more inliers than the true one, no search would have done better.
  int truth_beaten = 0, wrong = 0;
  std::vector<double> truth_inliers;
  for (const auto& f : run.frames) {
    truth_inliers.push_back(f.truth_inliers);
    if (!f.pose.success || f.pose.within) continue;
    ++wrong;
    if (f.pose.inliers > f.truth_inliers) ++truth_beaten;
  }
  if (!run.frames.empty())
    std::printf(
        "ground-truth pose: median %.0f inliers; of the %d solved frames outside the thresholds, %d have an "
        "estimate with more inliers than the ground truth (there the coordinates, not the search, fail)\n",
        median(truth_inliers), wrong, truth_beaten);
  if (!args.get("out").empty()) {
    const fs::path out = args.get("out");
    const std::vector<fs::path> pose_files = write_evaluation_files(out, scene, run, formats);
    std::printf("wrote %s/{frames.csv,coordinates.csv,summary.txt,summary.json} and %s%s\n", out.c_str(),
                count_of(static_cast<long long>(pose_files.size()), "pose file").c_str(),
                formats.visloc ? " (poses.txt: visloc format)" : "");
  }
  if (!args.get("report").empty()) {
    const fs::path dir = args.get("report");
    std::string names;
    for (const fs::path& f : write_evaluation_figures(dir, scene, run))
      names += (names.empty() ? "" : ",") + f.stem().string();
    std::printf("wrote %s/{%s}.png\n", dir.c_str(), names.c_str());
  }
  return 0;
}

// scr bench net's tables. Each section prints its rows under its header and adds them to `rows` (--json).
struct NetBench {
  std::string device;
  int threads = 0, runs = 0;
  // The variants timed side by side: fp32 as the network ran before precision and memory format were
  // options, then what the CPU's bf16 and channels-last give (bf16 rows only where the CPU reports it, or
  // on cuda). The cpu preset's own variant (its levels) is timed last.
  std::vector<NetVariant> variants;
  TrainOptions cpu = TrainOptions::preset_options("cpu");
  std::string forward_prefix = "full-frame CoordNet, 640x480, width 1, ";
  std::string local_prefix = "local network, " + std::to_string(cpu.model.input_width) + "x" +
                             std::to_string(cpu.model.input_height) + ", width 1, ";
  double forward_gflop = 0;  // the 640x480 forward's work (Table 1's 7 levels)
  int lw = 52;               // the label column: the fixed labels (headers, patch, speed-up, matrix product) fit in 52
  Json rows = Json::array();

  NetBench(std::string device_, int threads_, int runs_) : device(std::move(device_)), threads(threads_), runs(runs_) {
    if (device == "cuda") {
      variants = {NetVariant{"fp32", false, 7}, NetVariant{"fp32", true, 7}, NetVariant{"bf16", false, 7},
                  NetVariant{"bf16", true, 7}};
    } else {
      variants = {NetVariant{"fp32", false, 7}, NetVariant{"fp32", true, 7}};
      if (cpu_features().bf16())
        variants.insert(variants.end(), {NetVariant{"bf16", false, 7}, NetVariant{"bf16", true, 7}});
    }
    size_t label_width = static_cast<size_t>(lw);
    for (const NetVariant& v : variants)
      label_width =
          std::max({label_width, forward_prefix.size() + v.label().size(), local_prefix.size() + v.label().size()});
    for (const char* name : {"cpu", "cpu-table1", "paper"}) {
      const TrainOptions o = TrainOptions::preset_options(name);
      for (const NetVariant& v : step_variants_of(o, std::string(name) == "paper"))
        label_width = std::max(label_width, step_label(name, o, v).size());
    }
    lw = static_cast<int>(label_width);
    forward_gflop = forward_gflop_at(7);
  }

  // The training-step rows of a preset (the cpu preset's own levels added; the paper's step only in its
  // first and last variant on a CPU: 50 s a step on two cores).
  std::vector<NetVariant> step_variants_of(const TrainOptions& o, bool paper) const {
    if (o.model.architecture == kLocal) {
      std::vector<NetVariant> local;
      for (const NetVariant& v : variants) local.push_back(NetVariant{v.precision, v.channels_last, 7, kLocal});
      return local;
    }
    std::vector<NetVariant> out = variants;
    if (o.model.levels != 7)
      for (const NetVariant& v : variants) out.push_back(NetVariant{v.precision, v.channels_last, o.model.levels});
    if (paper && device != "cuda") out = {variants.front(), variants.back()};
    return out;
  }
  static std::string step_label(const char* name, const TrainOptions& o, const NetVariant& v) {
    char label[200];
    std::snprintf(label, sizeof label, "%s: width %.2g%s, %dx%d, batch %d, %s", name, o.model.width,
                  o.model.batch_norm ? " BN" : "", o.model.input_width, o.model.input_height, o.batch_size,
                  v.label().c_str());
    return std::string(label);
  }
  // The forward's work, so that each row also says its rate (GFLOP/s: two operations a multiply-add).
  static double forward_gflop_at(int levels) {
    return 2.0 * static_cast<double>(coord_net_forward_macs(1.0, 640, 480, levels)) / 1e9;
  }

  // Table 3: the full-frame forward in each variant, the cpu preset's local network, the patch network.
  // Returns the precisions the forward rows used, in their order.
  std::vector<std::string> forward_rows(const TimingStats& patch) {
    std::printf("\n%-*s %10s %10s %10s\n", lw, "forward (Table 3)", "median ms", "p90 ms", "GFLOP/s");
    double full_fp32_ms = 0;
    std::vector<std::string> precisions;
    for (const NetVariant& v : variants) {
      TimingStats full = time_full_frame_forward(1.0, 640, 480, device, runs, v);
      if (full_fp32_ms == 0) full_fp32_ms = full.median_ms;
      if (std::find(precisions.begin(), precisions.end(), v.precision) == precisions.end())
        precisions.push_back(v.precision);
      // (each count builds a width-1 network, 121 MB of weights: only for levels other than Table 1's)
      const double gflop = v.levels == 7 ? forward_gflop : forward_gflop_at(v.levels);
      const double rate = gflop / (full.median_ms / 1000.0);
      std::printf("%-*s %10.1f %10.1f %10.1f\n", lw, (forward_prefix + v.label()).c_str(), full.median_ms, full.p90_ms,
                  rate);
      rows.push_back({{"figure", "forward_full_frame_640x480"},
                      {"variant", v.label()},
                      {"precision", v.precision},
                      {"channels_last", v.channels_last},
                      {"device", device},
                      {"threads", threads},
                      {"median_ms", full.median_ms},
                      {"p90_ms", full.p90_ms},
                      {"gflop", gflop},
                      {"gflop_per_s", rate}});
    }
    // The cpu preset's local network at its own input: what one of its predictions costs.
    const double local_gflop =
        2.0 *
        static_cast<double>(coord_net_forward_macs(1.0, cpu.model.input_width, cpu.model.input_height, 7, kLocal)) /
        1e9;
    for (const NetVariant& v : variants) {
      const NetVariant lv{v.precision, v.channels_last, 7, kLocal};
      TimingStats t = time_full_frame_forward(1.0, cpu.model.input_width, cpu.model.input_height, device, runs, lv);
      const double rate = local_gflop / (t.median_ms / 1000.0);
      std::printf("%-*s %10.1f %10.1f %10.1f\n", lw, (local_prefix + v.label()).c_str(), t.median_ms, t.p90_ms, rate);
      rows.push_back({{"figure", "forward_local_" + std::to_string(cpu.model.input_width) + "x" +
                                     std::to_string(cpu.model.input_height)},
                      {"variant", lv.label()},
                      {"precision", v.precision},
                      {"channels_last", v.channels_last},
                      {"device", device},
                      {"threads", threads},
                      {"median_ms", t.median_ms},
                      {"p90_ms", t.p90_ms},
                      {"gflop", local_gflop},
                      {"gflop_per_s", rate}});
    }
    std::printf("%-*s %10.1f %10.1f\n", lw, "patch network, 1600 patches of 42x42, fp32", patch.median_ms,
                patch.p90_ms);
    std::printf("%-*s %10.1fx\n", lw, "full-frame speed-up (fp32)", patch.median_ms / full_fp32_ms);
    rows.push_back({{"figure", "forward_patch_1600"},
                    {"device", device},
                    {"threads", threads},
                    {"median_ms", patch.median_ms},
                    {"p90_ms", patch.p90_ms}});
    return precisions;
  }

  // The yardstick: a large matrix product's rate in each precision, and the forward's time at that rate
  // (a floor for the forward in practice: convolutions seldom run faster than the densest product).
  void yardstick_rows(const std::vector<std::string>& precisions) {
    constexpr int kMatmulN = 2048;
    std::printf("\n%-*s %10s %10s %10s\n", lw, "yardstick: 2048 x 2048 matrix product", "median ms", "GFLOP/s",
                "fwd at it");
    for (const std::string& precision : precisions) {
      TimingStats m = time_matmul(kMatmulN, precision, device, runs);
      const double rate = 2.0 * kMatmulN * kMatmulN * static_cast<double>(kMatmulN) / 1e9 / (m.median_ms / 1000.0);
      const double forward_ms = forward_gflop / rate * 1000.0;
      std::printf("%-*s %10.1f %10.1f %7.0f ms\n", lw, ("matrix product, " + precision).c_str(), m.median_ms, rate,
                  forward_ms);
      rows.push_back({{"figure", "matmul_2048"},
                      {"precision", precision},
                      {"device", device},
                      {"threads", threads},
                      {"median_ms", m.median_ms},
                      {"gflop_per_s", rate},
                      {"forward_full_frame_640x480_at_this_rate_ms", forward_ms}});
    }
    std::printf("(fwd at it: the 640x480 forward's %.1f GFLOP at the matrix product's rate)\n", forward_gflop);
    if (device == "cuda")
      std::printf(
          "(on cuda the fp32 product is cuBLAS's full fp32, while the fp32 convolutions may run in TF32 (the\n"
          " LibTorch line above): there the fp32 forward can beat the product's rate)\n");
  }

  // Training throughput per preset: forward + backward + Adam of one network on this command's threads.
  void train_step_rows() {
    std::printf("\n%-*s %10s %10s\n", lw, "training step (forward+backward+Adam)", "median ms", "images/s");
    for (const char* name : {"cpu", "cpu-table1", "paper"}) {
      const TrainOptions o = TrainOptions::preset_options(name);
      const bool paper_on_cpu = std::string(name) == "paper" && device != "cuda";  // 50 s a step on two cores
      for (const NetVariant& v : step_variants_of(o, std::string(name) == "paper")) {
        // One network on this command's threads: the preset's replicas are not modelled here (the trainer's
        // log gives the steps/s of a real run).
        TimingStats t = time_train_step(o.model.width, o.model.batch_norm, o.model.input_width, o.model.input_height,
                                        o.batch_size, device, std::max(1, runs / (paper_on_cpu ? 5 : 1)), v);
        std::printf("%-*s %10.1f %10.1f\n", lw, step_label(name, o, v).c_str(), t.median_ms,
                    o.batch_size * 1000.0 / t.median_ms);
        rows.push_back({{"figure", std::string("train_step_") + name},
                        {"architecture", v.architecture},
                        {"variant", v.label()},
                        {"precision", v.precision},
                        {"channels_last", v.channels_last},
                        {"levels", v.levels},
                        {"device", device},
                        {"threads", threads},
                        {"median_ms", t.median_ms},
                        {"images_per_s", o.batch_size * 1000.0 / t.median_ms}});
      }
    }
    std::printf("(one network on %d thread(s); a preset's replicas are not modelled: scr train logs its steps/s)\n",
                threads);
  }
};

int cmd_bench_net(int argc, char** argv) {
  Args args("bench net",
            "Network timings: full-frame forward at 640x480 vs the patch network on the solver's 1600 patches (Table "
            "3), the forward's GFLOP/s against a 2048 x 2048 matrix product's in the same precision (the forward's "
            "time at that rate is a practical floor), and training throughput per preset.");
  args.option("device", "NAME", "cpu | cuda | auto", "auto")
      .option("threads", "N", "LibTorch intra-op threads (0 = default)", "0")
      .option("runs", "N", "timed runs per figure (after one warm-up)", "5")
      .option("json", "FILE", "write the rows as JSON");
  if (!args.parse(argc, argv)) return 0;
  const std::string device = resolve_device(args.get("device"));
  const int threads = torch_threads(args.get_int("threads"));
  const int runs = args.get_int("runs");
  std::printf("device %s, %d threads, %d runs each; %s\n\n", device.c_str(), threads, runs, torch_build_info().c_str());
  std::printf("CoordNet width 1: %lld parameters (%.0f MB float32); patch network: %lld parameters\n",
              static_cast<long long>(coord_net_parameters(1.0)), coord_net_parameters(1.0) * 4.0 / (1024 * 1024),
              static_cast<long long>(patch_net_parameters()));
  NetBench bench(device, threads, runs);
  std::printf("CPU bf16 support: %s\n", cpu_features().describe().c_str());
  const TimingStats patch = time_patch_forward(1600, 200, device, std::max(1, runs / 2));
  std::printf("full-frame CoordNet width 1 at 640x480: %.1f GFLOP a forward (convolutions)\n", bench.forward_gflop);
  const std::vector<std::string> precisions = bench.forward_rows(patch);
  bench.yardstick_rows(precisions);
  bench.train_step_rows();
  if (!args.get("json").empty()) save_json_file(args.get("json"), bench.rows);
  return 0;
}

}  // namespace

cv::Mat predict_frame_coords(const Args& args, const Frame& frame) {
  const Model model = Model::load(args.get("model"), args.get("device"), args.get("precision"));
  return model.predict(frame.color);
}

// A CSV field: as it is, or in double quotes (a '"' doubled) where it holds a comma, a quote or a line break.
static std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

int localize_with_model(const Args& args) {
  if (args.positionals().empty()) throw UsageError("--model needs one or more IMAGE arguments");
  // Each image's camera: given (--intrinsics, or the image's line of --intrinsics-file), at the image's own
  // size; else the camera of --scene, else the one the model was trained with (model.json), else 7-Scenes'
  // colour camera, each as it is where the image has its size and scaled to the image otherwise (said once per
  // image size).
  if (!args.get("intrinsics").empty() && !args.get("intrinsics-file").empty())
    throw UsageError("give --intrinsics or --intrinsics-file, not both");
  std::optional<PinholeCamera> given;  // without a size: the image's
  if (!args.get("intrinsics").empty()) {
    double fx, fy, cx, cy;
    char end = 0;
    if (std::sscanf(args.get("intrinsics").c_str(), "%lf,%lf,%lf,%lf%c", &fx, &fy, &cx, &cy, &end) != 4 || !(fx > 0) ||
        !(fy > 0) || !std::isfinite(fx) || !std::isfinite(fy) || !std::isfinite(cx) || !std::isfinite(cy))
      throw UsageError("--intrinsics: expected FX,FY,CX,CY (pixels of the image at its own size; FX, FY above 0)");
    given = PinholeCamera{0, 0, fx, fy, cx, cy};
  }
  // model.json is read once, by Model::load: its training record comes with the model.
  Model model = Model::load(args.get("model"), args.get("device"), args.get("precision"));
  const TrainingScene& trained = model.training_scene();
  std::vector<ImageIntrinsicsEntry> listed;
  if (!args.get("intrinsics-file").empty()) listed = read_image_intrinsics_list(args.get("intrinsics-file"));
  PinholeCamera known = PinholeCamera::seven_scenes_color();
  std::string known_label = "the default camera (7-Scenes' colour camera: the model records none)";
  if (!args.get("scene").empty()) {
    const Scene scene = Scene::open(args.get("scene"), scene_options_from(args));
    known = scene.full_camera();
    known_label = "the camera of scene " + scene.name();
    for (const std::string& w : scene_mismatch_warnings(trained, scene))
      std::fprintf(stderr, "warning: %s\n", w.c_str());
  } else if (trained.has_camera) {
    known = trained.camera;
    known_label = "the model's training camera (" + trained.name + ")";
  }
  std::set<std::pair<int, int>> told;  // image sizes whose assumed camera was said
  auto camera_of = [&](const std::string& path, const cv::Mat& color) {
    if (given) return PinholeCamera{color.cols, color.rows, given->fx, given->fy, given->cx, given->cy};
    if (!args.get("intrinsics-file").empty()) {
      const ImageIntrinsicsEntry* e = find_image_intrinsics(listed, path);
      if (!e) throw Error(args.get("intrinsics-file") + ": no line for image '" + path + "' (name fx fy cx cy)");
      return PinholeCamera{color.cols, color.rows, e->fx, e->fy, e->cx, e->cy};
    }
    const ImageCamera c = camera_for_image(known, known_label, color.cols, color.rows);
    if (!c.assumed.empty() && told.insert({color.cols, color.rows}).second)
      std::fprintf(stderr, "%s: %s (give --intrinsics or --intrinsics-file if it is not)\n", path.c_str(),
                   c.assumed.c_str());
    return c.camera;
  };
  const PoseFormats formats = pose_formats_from(args);
  SolverOptions so = solver_options_from(args);
  int failures = 0;
  std::vector<PosedImage> posed;                                                             // for --out
  std::string verdicts = "image,success,inliers,correspondences,inlier_share,confidence\n";  // --out's confidence.csv
  for (size_t i = 0; i < args.positionals().size(); ++i) {
    const std::string& path = args.positionals()[i];
    cv::Mat color = read_color_image(path);
    const PinholeCamera cam = camera_of(path, color);
    // The image's key: a scene frame's own (seq-XX/frame-NNNNNN.color.png), so it gets scr eval's pose.
    LocalizeResult r = localize_image(model, color, cam, so, GridOptions{}, args.get_u64("seed"), image_key(path));
    const int n = r.solver.usable_correspondences;
    verdicts += csv_field(path) + "," + (r.solver.success ? "1," : "0,") + std::to_string(r.solver.inlier_count) + "," +
                std::to_string(n) + "," + format_fixed(n > 0 ? double(r.solver.inlier_count) / n : 0.0, "%.4f") + "," +
                to_string(pose_confidence(r.solver.success, r.solver.inlier_count, n)) + "\n";
    if (!r.solver.success) {
      std::fprintf(stderr, "%s: no pose (%s)\n", path.c_str(), r.solver.reason.c_str());
      ++failures;
      continue;
    }
    std::printf("%s\n", format_pose_estimate(PoseEstimate{path, r.solver.cam_from_world}).c_str());
    posed.push_back(posed_image_file(path, static_cast<int>(i), r.solver.world_from_cam, cam));
    std::fprintf(stderr, "%s: %s, network %.0f ms, solver %.1f ms\n", path.c_str(),
                 describe_confidence(true, r.solver.inlier_count, n).c_str(), r.network_ms, r.solver.timings.total_ms);
  }
  if (!args.get("out").empty()) {
    const size_t n = write_pose_files(args.get("out"), posed, formats).size();
    write_file_atomic(fs::path(args.get("out")) / "confidence.csv", verdicts);
    std::fprintf(stderr, "wrote %s and confidence.csv (each pose's verdict) to %s\n",
                 count_of(static_cast<long long>(n), "pose file").c_str(), args.get("out").c_str());
  }
  return failures ? 1 : 0;
}

namespace {

Command reg_train("train", "train the full-frame Coordinate CNN for a scene (presets paper | cpu)", cmd_train);
Command reg_eval("eval", "localise a scene's test split with a model and print the paper's tables", cmd_eval);
Command reg_bench("bench net", "forward time full-frame vs patch network, training throughput per preset",
                  cmd_bench_net);

}  // namespace
}  // namespace scr::cli
