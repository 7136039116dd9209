#include "panels/training_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "panels/option_editor.h"
#include "panels/plot.h"

namespace scr::ui {
namespace {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "-";
  char buf[32];
  int t = static_cast<int>(std::lround(s));
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%dh%02dm", t / 3600, (t / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dm%02ds", t / 60, t % 60);
  return buf;
}

void push_message(TrainingHistory& h, const std::string& m) {
  h.messages.push_back(m);
  while (h.messages.size() > 50) h.messages.pop_front();
}

// The option fields a user changes most (from the registry: the keys, ranges and help of the configs and of
// scr train's flags); anything else comes with the preset (or a --train-config file).
bool edit_options(TrainOptions& o) {
  return edit_fields(train_option_fields(),
                     {{"width", "batch_size"},
                      {"input_width", "input_height"},
                      {"learning_rate", "schedule"},
                      {"max_steps", "epochs"},
                      {"validate_every", "validation_frames"},
                      {"log_every", "checkpoint_every"},
                      {"workers", "torch_threads", "replicas"},
                      {"augment", "device", "precision"},
                      {"levels", "loss_clamp_m"}},
                     o, "scr train", 90.0f);
}

}  // namespace

void apply_event(TrainingHistory& h, const TrainEvent& e) {
  using K = TrainEvent::Kind;
  switch (e.kind) {
    case K::kStep:
      h.step.push_back(static_cast<double>(e.step));
      h.loss.push_back(e.loss);
      h.learning_rate.push_back(e.learning_rate);
      h.last_step = e.step;
      h.total_steps = e.total_steps;
      h.epoch = e.epoch;
      h.steps_per_s = e.steps_per_s;
      h.eta_s = e.eta_s;
      h.elapsed_s = e.elapsed_s;
      h.budget_s = e.budget_s;
      h.used_s = e.used_s;
      ++h.step_events;
      break;
    case K::kValidation: {
      h.val_step.push_back(static_cast<double>(e.step));
      h.val_error_m.push_back(e.validation.median_coord_error_m);
      h.val_within.push_back(e.validation.within_share);
      ++h.validation_events;
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "step %lld: validation on %d frames: median coord error %.1f cm, %.0f%% within 5 cm / 5 deg",
                    static_cast<long long>(e.step), e.validation.frames, e.validation.median_coord_error_m * 100,
                    e.validation.within_share * 100);
      push_message(h, buf);
      break;
    }
    case K::kCheckpoint:
      h.last_checkpoint = e.message;
      push_message(h, "step " + std::to_string(e.step) + ": checkpoint " + e.message);
      break;
    case K::kMessage:
      push_message(h, e.message);
      break;
    case K::kFinished:
      h.outcome = "finished";
      h.last_step = e.step;
      push_message(h, "finished after " + std::to_string(e.step) + " steps");
      break;
    case K::kStopped:
      h.outcome = "stopped";
      push_message(h, "stopped at step " + std::to_string(e.step));
      break;
    case K::kFailed:
      h.outcome = "failed: " + e.message;
      push_message(h, "FAILED: " + e.message);
      break;
  }
}

namespace {

// Always visible: the preset, the run's buttons, its progress (the budget's time, or the steps).
void draw_run_controls(const TrainingView& view, TrainOptions& options, TrainingPanelState& st, TrainingAction& a) {
  const TrainingHistory& h = *view.history;
  ImGui::BeginDisabled(view.running);
  ImGui::SetNextItemWidth(90);
  if (ImGui::Combo("preset", &st.preset, "paper\0cpu\0cpu-table1\0")) {
    static const char* const names[] = {"paper", "cpu", "cpu-table1"};
    options = TrainOptions::preset_options(names[st.preset]);
  }
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(view.running || !view.has_scene);
  if (ImGui::Button("Start")) a.start = true;
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!view.running);
  if (!view.paused) {
    if (ImGui::Button("Pause")) a.pause = true;
  } else if (ImGui::Button("Resume")) {
    a.resume = true;
  }
  ImGui::SameLine();
  if (ImGui::Button("Stop")) a.stop = true;
  ImGui::EndDisabled();
  ImGui::SameLine();
  const char* state =
      view.running ? (view.paused ? "paused" : "running") : (h.outcome.empty() ? "idle" : h.outcome.c_str());
  ImGui::TextUnformatted(state);
  if (h.budget_s > 0) {  // a time budget: the bar is the time; the steps that fit are re-planned as it runs
    char overlay[128];
    std::snprintf(overlay, sizeof overlay, "%s of %s   step %lld of about %lld", format_duration(h.used_s).c_str(),
                  format_duration(h.budget_s).c_str(), static_cast<long long>(h.last_step),
                  static_cast<long long>(h.total_steps));
    ImGui::ProgressBar(static_cast<float>(std::min(1.0, h.used_s / h.budget_s)), ImVec2(-1, 0), overlay);
    ImGui::Text("%.2f it/s   ETA %s   epoch %.1f   elapsed %s", h.steps_per_s, format_duration(h.eta_s).c_str(),
                h.epoch, format_duration(h.elapsed_s).c_str());
  } else if (h.total_steps > 0) {
    char overlay[96];
    std::snprintf(overlay, sizeof overlay, "step %lld / %lld", static_cast<long long>(h.last_step),
                  static_cast<long long>(h.total_steps));
    ImGui::ProgressBar(static_cast<float>(h.last_step) / h.total_steps, ImVec2(-1, 0), overlay);
    ImGui::Text("%.2f it/s   ETA %s   epoch %.1f   elapsed %s", h.steps_per_s, format_duration(h.eta_s).c_str(),
                h.epoch, format_duration(h.elapsed_s).c_str());
  }
  if (!view.snapshot_note.empty()) {
    ImGui::TextDisabled("%s", view.snapshot_note.c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("show frame")) a.show_snapshot_frame = true;
  }
}

// The training's curves: a 2 x 2 grid of plots when there is room, else one column; they share the height left.
void draw_curves(const TrainingHistory& h) {
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const bool two = avail.x > 440;
  const float spacing = ImGui::GetStyle().ItemSpacing.x;
  const float plot_w = two ? (avail.x - spacing) * 0.5f : avail.x;
  const float title_h = ImGui::GetTextLineHeightWithSpacing();
  const int rows = two ? 2 : 4;
  const float plot_h = std::max(60.0f, (avail.y - rows * (title_h + 2 * ImGui::GetStyle().ItemSpacing.y)) / rows - 2);
  auto cell = [&](int i, const char* title, const std::vector<PlotSeries>& series, PlotOptions o) {
    if (two && i % 2 == 1) ImGui::SameLine();
    o.height_px = plot_h;
    ImGui::BeginChild(title, ImVec2(plot_w, plot_h + title_h + 2), false,
                      ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
    draw_plot(title, series, o);
    ImGui::EndChild();
  };
  PlotOptions loss_opts;
  loss_opts.log_y = true;
  loss_opts.y_format = "%.3g m";
  cell(0, "training loss", {{"loss", h.step, h.loss, IM_COL32(90, 180, 255, 255)}}, loss_opts);
  PlotOptions lr_opts;
  lr_opts.y_format = "%.1e";
  lr_opts.y_from_zero = true;
  cell(1, "learning rate", {{"lr", h.step, h.learning_rate, IM_COL32(250, 190, 60, 255)}}, lr_opts);
  PlotOptions err_opts;
  err_opts.y_scale = 100.0;
  err_opts.y_format = "%.3g cm";
  err_opts.y_from_zero = true;
  cell(2, "validation: median coordinate error", {{"error", h.val_step, h.val_error_m, IM_COL32(255, 110, 90, 255)}},
       err_opts);
  PlotOptions acc_opts;
  acc_opts.y_scale = 100.0;
  acc_opts.y_format = "%.0f%%";
  acc_opts.y_fixed = true;
  acc_opts.y_lo = 0;
  acc_opts.y_hi = 100;
  cell(3, "validation: within 5 cm / 5 deg", {{"accuracy", h.val_step, h.val_within, IM_COL32(120, 230, 120, 255)}},
       acc_opts);
}

// The panel's copy of the training options and where the run goes.
void draw_options_tab(const TrainingView& view, TrainOptions& options, TrainingPanelState& st) {
  ImGui::BeginDisabled(view.running);
  ImGui::TextDisabled("The panel's copy of the training options: Start uses it.");
  if (edit_options(options)) options.preset = "custom";
  ImGui::SetNextItemWidth(-100);
  ImGui::InputText("model folder", st.out_dir, sizeof st.out_dir);
  ImGui::Checkbox("resume from its checkpoint", &st.resume);
  ImGui::SameLine();
  ImGui::Checkbox("replace the model it holds", &st.replace);
  ImGui::EndDisabled();
}

// Loading a model folder for browsing, and copying the run's latest checkpoint.
void draw_models_tab(const TrainingView& view, const TrainOptions& options, TrainingPanelState& st, TrainingAction& a) {
  const TrainingHistory& h = *view.history;
  ImGui::TextWrapped("%s", view.model_status.c_str());
  ImGui::TextUnformatted("Load a model folder (model.json + weights.pt) for browsing:");
  ImGui::SetNextItemWidth(-110);
  ImGui::InputText("##modeldir", st.model_dir, sizeof st.model_dir);
  ImGui::SameLine();
  ImGui::BeginDisabled(view.model_loading);
  if (ImGui::Button("Load model")) a.load_model = std::string(st.model_dir);
  if (ImGui::Button("Load the run's latest checkpoint") && st.out_dir[0]) {
    std::snprintf(st.model_dir, sizeof st.model_dir, "%s", st.out_dir);
    a.load_model = std::string(st.model_dir);
  }
  ImGui::EndDisabled();
  ImGui::Separator();
  ImGui::TextWrapped(
      "The run writes a checkpoint into its model folder every %d steps and on Stop. Save a copy of "
      "the latest one to:",
      options.checkpoint_every);
  ImGui::SetNextItemWidth(-110);
  ImGui::InputText("##copydir", st.copy_dir, sizeof st.copy_dir);
  ImGui::SameLine();
  ImGui::BeginDisabled(h.last_checkpoint.empty());
  if (ImGui::Button("Save copy")) a.copy_checkpoint = std::string(st.copy_dir);
  ImGui::EndDisabled();
  if (!view.notice.empty()) ImGui::TextWrapped("%s", view.notice.c_str());
}

}  // namespace

TrainingAction draw_training_panel(const TrainingView& view, TrainOptions& options, TrainingPanelState& st) {
  TrainingAction a;
  const TrainingHistory& h = *view.history;
  draw_run_controls(view, options, st, a);
  if (!ImGui::BeginTabBar("##training_tabs")) return a;
  if (ImGui::BeginTabItem("Curves")) {
    draw_curves(h);
    ImGui::EndTabItem();
  }
  if (ImGui::BeginTabItem("Options")) {
    draw_options_tab(view, options, st);
    ImGui::EndTabItem();
  }
  if (ImGui::BeginTabItem("Models")) {
    draw_models_tab(view, options, st, a);
    ImGui::EndTabItem();
  }
  if (ImGui::BeginTabItem("Log")) {
    ImGui::BeginChild("##log", ImVec2(0, 0), true);
    for (const std::string& m : h.messages) ImGui::TextWrapped("%s", m.c_str());
    if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY() - 4) ImGui::SetScrollHereY(1.0f);
    ImGui::EndChild();
    ImGui::EndTabItem();
  }
  ImGui::EndTabBar();
  return a;
}

}  // namespace scr::ui
