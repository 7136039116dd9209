// An ImGui editor for any field of an options registry (core/option_fields.h): a number box clamped to the
// field's range, a checkbox, or a combo of its choices, labelled by its config key, with its help, unit and
// range as the tooltip. The Studio's option editors are made of these, so they show the names and limits
// `scr`'s flags and the JSON configs use.
#pragma once

#include <imgui.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/option_fields.h"

namespace scr::ui {

template <class S>
bool edit_field(const OptionField<S>& f, S& s, float width = 110.0f) {
  bool changed = false;
  ImGui::SetNextItemWidth(width);
  switch (f.type) {
    case FieldType::kInt: {
      int& v = s.*f.int_field;
      changed = ImGui::InputInt(f.key, &v);
      v = std::clamp(v, static_cast<int>(f.lo), static_cast<int>(f.hi));
      break;
    }
    case FieldType::kU64: {
      uint64_t& v = s.*f.u64_field;
      changed = ImGui::InputScalar(f.key, ImGuiDataType_U64, &v);
      break;
    }
    case FieldType::kDouble: {
      double& v = s.*f.double_field;
      changed = ImGui::InputDouble(f.key, &v, 0, 0, "%.4g");
      v = std::clamp(v, f.lo, f.hi);
      break;
    }
    case FieldType::kBool:
      changed = ImGui::Checkbox(f.key, &(s.*f.bool_field));
      break;
    case FieldType::kText: {
      std::vector<std::string> choices;
      std::string c = f.choices;
      for (size_t a = 0, b = 0; b != std::string::npos; a = b + 1) {
        b = c.find('|', a);
        choices.push_back(c.substr(a, b == std::string::npos ? std::string::npos : b - a));
      }
      std::string& v = s.*f.text_field;
      if (ImGui::BeginCombo(f.key, v.c_str())) {
        for (const std::string& choice : choices)
          if (ImGui::Selectable(choice.c_str(), choice == v)) {
            changed = choice != v;
            v = choice;
          }
        ImGui::EndCombo();
      }
      break;
    }
  }
  if (ImGui::IsItemHovered()) {
    std::string tip = std::string(f.help) + (*f.unit ? std::string(" (") + f.unit + ")" : "");
    if (f.is_number() || f.type == FieldType::kText) tip += "\n" + f.allowed();
    if (*f.flag) tip += std::string("\nscr train --") + f.flag;
    ImGui::SetTooltip("%s", tip.c_str());
  }
  return changed;
}

// The fields named by `rows` (each row on one line), from `fields`; true if any changed.
template <class S>
bool edit_fields(const std::vector<OptionField<S>>& fields, const std::vector<std::vector<const char*>>& rows, S& s,
                 float width = 110.0f) {
  bool changed = false;
  for (const auto& row : rows)
    for (size_t k = 0; k < row.size(); ++k) {
      const OptionField<S>* f = find_field(fields, row[k]);
      if (!f) continue;
      if (k > 0) ImGui::SameLine();
      changed |= edit_field(*f, s, width);
    }
  return changed;
}

}  // namespace scr::ui
