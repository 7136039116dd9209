#include "panels/ransac_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "panels/option_editor.h"
#include "vis/image_vis.h"

namespace scr::ui {
namespace {

ImU32 rgb(const std::array<uint8_t, 3>& c, int alpha = 255) { return IM_COL32(c[0], c[1], c[2], alpha); }

ImU32 heat(float t) {
  const cv::Vec3b c = heat_color(std::clamp(t, 0.0f, 1.0f));
  return IM_COL32(c[0], c[1], c[2], 255);
}

// The solver's fields from its registry (solver_fields(): the keys, ranges and help of `scr`'s flags), the
// paper's symbol first; then the base seed. threads is left out: it does not change a pose.
bool edit_solver(SolverOptions& o, uint64_t& base_seed) {
  bool changed = edit_fields(solver_fields(),
                             {{"hypotheses", "inlier_threshold_px", "max_draws_per_hypothesis"},
                              {"refinement_steps", "refinement_max_inliers", "refinement_min_inliers"},
                              {"refine_max_iterations", "refine_initial_damping"},
                              {"refine_min_step", "refine_min_relative_decrease"}},
                             o, "scr localize", 90.0f);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  int seed = static_cast<int>(base_seed);
  if (ImGui::InputInt("seed", &seed)) {
    base_seed = static_cast<uint64_t>(std::max(0, seed));
    changed = true;
  }
  return changed;
}

void describe(const RansacRun& run, int step) {
  const PlayerStep s = player_step(run, step);
  const SolverTrace& t = run.result.trace;
  if (s.kind == PlayerStep::Kind::kHypothesis) {
    const HypothesisTrace& h = t.hypotheses[s.index];
    if (h.valid)
      ImGui::Text("hypothesis %d / %zu: score %d inliers (%d draw%s)%s", s.index + 1, t.hypotheses.size(), h.score,
                  h.draws, h.draws == 1 ? "" : "s", s.index == t.winner ? "  - the winner" : "");
    else
      ImGui::Text("hypothesis %d / %zu: no valid pose in %d draws", s.index + 1, t.hypotheses.size(), h.draws);
  } else if (s.kind == PlayerStep::Kind::kRefinement) {
    const RefinementView& r = run.refinement[s.index];
    ImGui::Text("refinement step %d / %zu: %d inliers of the starting pose, %d used, RMS %.2f -> %.2f px", s.index + 1,
                run.refinement.size(), r.inliers, r.used, r.rms_before_px, r.rms_after_px);
    ImGui::Text("pose change %.3f deg, %.2f cm", r.change.rotation_deg, r.change.translation_m * 100);
  } else if (run.result.success) {
    ImGui::Text(
        "final pose: %d inliers; against the ground truth %.2f deg, %.1f cm (winner before refinement: "
        "%.2f deg, %.1f cm)",
        run.result.inlier_count, run.final_error.rotation_deg, run.final_error.translation_m * 100,
        run.winner_error.rotation_deg, run.winner_error.translation_m * 100);
  } else {
    ImGui::Text("no pose: %s", run.result.reason.c_str());
  }
}

// The frame with the step's correspondences; the hypothesis' 4 samples on top.
void overlay(const RansacRun& run, const GlTexture* tex, int step, float max_w, float max_h, RansacDrawn* drawn) {
  const float iw = static_cast<float>(run.color.cols), ih = static_cast<float>(run.color.rows);
  if (iw <= 0 || ih <= 0) return;
  const float s = std::max(0.05f, std::min(max_w / iw, max_h / ih));
  const float w = std::floor(iw * s), h = std::floor(ih * s);
  ImVec2 p0 = ImGui::GetCursorScreenPos();
  p0 = ImVec2(std::floor(p0.x), std::floor(p0.y));
  ImGui::Dummy(ImVec2(w, h));
  ImDrawList* dl = ImGui::GetWindowDrawList();
  if (tex && !tex->empty()) dl->AddImage(tex->imgui_id(), p0, ImVec2(p0.x + w, p0.y + h));
  auto at = [&](const Eigen::Vector2d& px) {
    return ImVec2(p0.x + static_cast<float>((px.x() + 0.5) * s), p0.y + static_cast<float>((px.y() + 0.5) * s));
  };
  const std::vector<Mark>& marks = step_marks(run, step);
  const PlayerStep ps = player_step(run, step);
  const std::vector<uint8_t>* used =
      ps.kind == PlayerStep::Kind::kRefinement ? &run.refinement[ps.index].used_mask : nullptr;
  const float r = std::clamp(0.2f * s * iw / 40.0f, 1.0f, 3.0f);  // a marker 40 % of a grid cell wide
  int green = 0, red = 0;
  for (size_t i = 0; i < run.correspondences.size() && i < marks.size(); ++i) {
    if (marks[i] == Mark::kUnusable) continue;
    const ImVec2 c = at(run.correspondences[i].pixel);
    const bool in = marks[i] == Mark::kInlier;
    const float rr = used && (*used)[i] ? r + 1.5f : r;
    dl->AddRectFilled(ImVec2(c.x - rr, c.y - rr), ImVec2(c.x + rr, c.y + rr), rgb(in ? kInlierRgb : kOutlierRgb));
    (in ? green : red) += 1;
  }
  if (drawn) {
    drawn->image = {p0.x, p0.y, w, h};
    drawn->scale = s;
    drawn->inliers_drawn = green;
    drawn->outliers_drawn = red;
  }
  if (ps.kind == PlayerStep::Kind::kHypothesis) {
    const HypothesisTrace& hyp = run.result.trace.hypotheses[ps.index];
    for (int j = 0; j < 4; ++j) {
      const int i = hyp.sample[j];
      if (i < 0 || i >= static_cast<int>(run.correspondences.size())) continue;
      const ImVec2 c = at(run.correspondences[i].pixel);
      const float q = r + 5.0f;
      // A yellow square ring (4 filled bars: exact colours, no anti-aliasing) around the point.
      const ImU32 y = rgb(kSampleRgb);
      dl->AddRectFilled(ImVec2(c.x - q, c.y - q), ImVec2(c.x + q, c.y - q + 3), y);
      dl->AddRectFilled(ImVec2(c.x - q, c.y + q - 3), ImVec2(c.x + q, c.y + q), y);
      dl->AddRectFilled(ImVec2(c.x - q, c.y - q), ImVec2(c.x - q + 3, c.y + q), y);
      dl->AddRectFilled(ImVec2(c.x + q - 3, c.y - q), ImVec2(c.x + q, c.y + q), y);
      if (drawn) drawn->sample_screen.push_back({c.x, c.y});
    }
  }
}

// Every hypothesis' score as a bar; click one to show it.
void score_chart(const RansacRun& run, RansacPlayerState& st, bool& step_changed) {
  const SolverTrace& t = run.result.trace;
  const int k = static_cast<int>(t.hypotheses.size());
  if (k == 0) return;
  ImGui::Text("scores of all %d hypotheses (%d valid, best %d)", k, run.result.valid_hypotheses, run.max_score);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const float w = std::max(100.0f, ImGui::GetContentRegionAvail().x), h = 70.0f;
  ImGui::InvisibleButton("##scores", ImVec2(w, h + 10));
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + w, p0.y + h + 10), IM_COL32(22, 24, 28, 255));
  const float bw = w / k, top = p0.y + 10, bottom = p0.y + h + 10;
  const float max_score = static_cast<float>(std::max(1, run.max_score));
  const PlayerStep shown = player_step(run, st.step);
  for (int i = 0; i < k; ++i) {
    const HypothesisTrace& hyp = t.hypotheses[i];
    const float x0 = p0.x + i * bw, x1 = std::max(x0 + 1.0f, p0.x + (i + 1) * bw - (bw > 3 ? 1.0f : 0.0f));
    const float bh = hyp.valid ? std::max(1.0f, h * hyp.score / max_score) : 1.0f;
    const ImU32 c = !hyp.valid      ? IM_COL32(70, 70, 76, 255)
                    : i == t.winner ? rgb(kWinnerRgb)
                                    : heat(hyp.score / max_score);
    dl->AddRectFilled(ImVec2(x0, bottom - bh), ImVec2(x1, bottom), c);
  }
  if (t.winner >= 0) {
    const float x = p0.x + (t.winner + 0.5f) * bw;
    dl->AddTriangleFilled(ImVec2(x - 5, p0.y), ImVec2(x + 5, p0.y), ImVec2(x, p0.y + 8), rgb(kWinnerRgb));
  }
  if (shown.kind == PlayerStep::Kind::kHypothesis) {
    const float x0 = p0.x + shown.index * bw;
    dl->AddRect(ImVec2(x0 - 1, top - 1), ImVec2(x0 + std::max(bw, 2.0f) + 1, bottom + 1), IM_COL32(255, 255, 255, 255));
  }
  if (ImGui::IsItemHovered()) {
    const int i = std::clamp(static_cast<int>((ImGui::GetIO().MousePos.x - p0.x) / bw), 0, k - 1);
    ImGui::SetTooltip("hypothesis %d: %s%d inliers", i + 1, t.hypotheses[i].valid ? "" : "invalid, ",
                      t.hypotheses[i].score);
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      st.step = i;
      st.playing = false;
      step_changed = true;
    }
  }
}

void refinement_table(const RansacRun& run, RansacPlayerState& st, bool& step_changed) {
  if (run.refinement.empty()) {
    ImGui::TextDisabled("no refinement steps (R = 0, or fewer than Q inliers)");
    return;
  }
  const int k = static_cast<int>(run.result.trace.hypotheses.size());
  if (!ImGui::BeginTable("##refinement", 5,
                         ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit))
    return;
  ImGui::TableSetupColumn("step");
  ImGui::TableSetupColumn("inliers");
  ImGui::TableSetupColumn("used");
  ImGui::TableSetupColumn("RMS px before -> after");
  ImGui::TableSetupColumn("pose change");
  ImGui::TableHeadersRow();
  for (size_t r = 0; r < run.refinement.size(); ++r) {
    const RefinementView& v = run.refinement[r];
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    char label[32];
    std::snprintf(label, sizeof label, "%zu", r + 1);
    if (ImGui::Selectable(label, st.step == k + static_cast<int>(r), ImGuiSelectableFlags_SpanAllColumns)) {
      st.step = k + static_cast<int>(r);
      st.playing = false;
      step_changed = true;
    }
    ImGui::TableNextColumn();
    ImGui::Text("%d", v.inliers);
    ImGui::TableNextColumn();
    ImGui::Text("%d", v.used);
    ImGui::TableNextColumn();
    ImGui::Text("%.2f -> %.2f", v.rms_before_px, v.rms_after_px);
    ImGui::TableNextColumn();
    ImGui::Text("%.3f deg  %.2f cm", v.change.rotation_deg, v.change.translation_m * 100);
  }
  ImGui::EndTable();
}

}  // namespace

bool draw_source_editor(CoordinateSource& s, bool has_model) {
  bool changed = false;
  int kind = s.oracle ? 1 : 0;
  ImGui::SetNextItemWidth(200);
  if (ImGui::Combo("source", &kind, "model prediction\0ground truth (oracle)\0")) {
    s.oracle = kind == 1;
    changed = true;
  }
  if (s.oracle) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    float noise = static_cast<float>(s.noise_px);
    if (ImGui::SliderFloat("noise px", &noise, 0.0f, 20.0f, "%.1f")) {
      s.noise_px = noise;
      changed = true;
    }
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    float out = static_cast<float>(s.outlier_ratio * 100);
    if (ImGui::SliderFloat("outliers", &out, 0.0f, 95.0f, "%.0f%%")) {
      s.outlier_ratio = out / 100.0;
      changed = true;
    }
    ImGui::SameLine();
    int mode = s.outlier_mode == "shuffle" ? 1 : 0;
    ImGui::SetNextItemWidth(80);
    if (ImGui::Combo("##outmode", &mode, "box\0shuffle\0")) {
      s.outlier_mode = mode == 1 ? "shuffle" : "box";
      changed = true;
    }
  } else if (!has_model) {
    ImGui::SameLine();
    ImGui::TextDisabled("(no model loaded)");
  }
  return changed;
}

RansacPlayerAction draw_ransac_player(const RansacPlayerView& view, RansacPlayerState& st, CoordinateSource& source,
                                      SolverOptions& solver, uint64_t& seed, RansacDrawn* drawn) {
  RansacPlayerAction a;
  a.rerun |= draw_source_editor(source, view.has_model);
  a.rerun |= edit_solver(solver, seed);
  const RansacRun* run = view.run;
  if (!run || !run->error.empty()) {
    if (view.busy) ImGui::TextDisabled("running the solver ...");
    if (run && !run->error.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.5f, 0.4f, 1.0f));
      ImGui::TextWrapped("%s: %s", run->id.name().c_str(), run->error.c_str());
      ImGui::PopStyleColor();
    } else if (!view.hint.empty()) {
      ImGui::TextDisabled("%s", view.hint.c_str());
    }
    return a;
  }
  const int steps = player_step_count(*run);
  const int k = static_cast<int>(run->result.trace.hypotheses.size());
  st.step = std::clamp(st.step, 0, steps - 1);
  const int before = st.step;
  // Transport.
  if (ImGui::Button("|<")) st.step = 0;
  ImGui::SameLine();
  if (ImGui::Button("<")) st.step = std::max(0, st.step - 1);
  ImGui::SameLine();
  if (ImGui::Button(st.playing ? "Pause" : "Play")) {
    st.playing = !st.playing;
    if (st.playing && st.step >= steps - 1) st.step = 0;
    st.play_clock_s = 0;
  }
  ImGui::SameLine();
  if (ImGui::Button(">")) st.step = std::min(steps - 1, st.step + 1);
  ImGui::SameLine();
  if (ImGui::Button(">|")) st.step = steps - 1;
  ImGui::SameLine();
  ImGui::BeginDisabled(run->result.trace.winner < 0);
  if (ImGui::Button("winner")) st.step = std::max(0, run->result.trace.winner);
  ImGui::SameLine();
  if (ImGui::Button("refinement")) st.step = std::min(steps - 1, k);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80);
  ImGui::SliderFloat("steps/s", &st.steps_per_s, 1.0f, 60.0f, "%.0f");
  ImGui::SetNextItemWidth(-1);
  ImGui::SliderInt("##step", &st.step, 0, steps - 1, "step %d");
  if (st.playing) {
    st.play_clock_s += view.dt_s;
    const int advance = static_cast<int>(st.play_clock_s * st.steps_per_s);
    if (advance > 0) {
      st.play_clock_s -= advance / st.steps_per_s;
      st.step = std::min(steps - 1, st.step + advance);
      if (st.step >= steps - 1) st.playing = false;
    }
  }
  bool chart_changed = false;
  ImGui::Text("%s, %s: %d correspondences usable of %zu", run->id.name().c_str(), run->source_label.c_str(),
              run->result.usable_correspondences, run->correspondences.size());
  describe(*run, st.step);
  ImGui::TextColored(ImVec4(0.16f, 0.86f, 0.24f, 1), "inliers");
  ImGui::SameLine();
  ImGui::TextColored(ImVec4(0.92f, 0.18f, 0.18f, 1), "outliers");
  ImGui::SameLine();
  ImGui::TextColored(ImVec4(1.0f, 0.9f, 0.0f, 1), "sampled 4");
  ImGui::SameLine();
  ImGui::TextColored(ImVec4(1.0f, 0.0f, 1.0f, 1), "winner");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80);
  if (ImGui::SliderInt("3D frustums", &st.frustums, 0, 256)) a.step_changed = true;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float table_h =
      26.0f + ImGui::GetTextLineHeightWithSpacing() * (std::min<size_t>(run->refinement.size(), 8) + 1);
  overlay(*run, view.color_tex, st.step, avail.x, std::max(80.0f, avail.y - 110.0f - table_h), drawn);
  score_chart(*run, st, chart_changed);
  refinement_table(*run, st, chart_changed);
  a.step_changed |= chart_changed || st.step != before;
  return a;
}

}  // namespace scr::ui
