// An ImGui editor for any field of an options registry (core/option_fields.h): a number box clamped to the
// field's range, a checkbox, or a combo of its choices, labelled by its config key (after the paper's symbol
// where it has one), with its help, unit, range and the `scr` flag that sets it as the tooltip. The Studio's
// option editors are made of these, so they show the names and limits `scr`'s flags and the JSON configs use.
#pragma once

#include <imgui.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/option_fields.h"

namespace scr::ui {

// `command` is the scr command whose flag sets the field ("scr train", "scr localize").
template <class S>
bool edit_field(const OptionField<S>& f, S& s, const char* command, float width = 110.0f) {
  bool changed = false;
  ImGui::SetNextItemWidth(width);
  const std::string label = *f.symbol ? std::string(f.symbol) + " " + f.key : std::string(f.key);
  switch (f.type) {
    case FieldType::kInt: {
      int& v = f.template get<int>(s);
      changed = ImGui::InputInt(label.c_str(), &v);
      v = std::clamp(v, static_cast<int>(f.lo), static_cast<int>(f.hi));
      break;
    }
    case FieldType::kU64: {
      uint64_t& v = f.template get<uint64_t>(s);
      changed = ImGui::InputScalar(label.c_str(), ImGuiDataType_U64, &v);
      break;
    }
    case FieldType::kDouble: {
      double& v = f.template get<double>(s);
      changed = ImGui::InputDouble(label.c_str(), &v, 0, 0, "%.4g");
      v = std::clamp(v, f.lo, f.hi);
      break;
    }
    case FieldType::kBool:
      changed = ImGui::Checkbox(label.c_str(), &f.template get<bool>(s));
      break;
    case FieldType::kText: {
      std::vector<std::string> choices;
      std::string c = f.choices;
      for (size_t a = 0, b = 0; b != std::string::npos; a = b + 1) {
        b = c.find('|', a);
        choices.push_back(c.substr(a, b == std::string::npos ? std::string::npos : b - a));
      }
      std::string& v = f.template get<std::string>(s);
      if (ImGui::BeginCombo(label.c_str(), v.c_str())) {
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
    if (*f.flag) tip += std::string("\n") + command + " --" + f.flag;
    ImGui::SetTooltip("%s", tip.c_str());
  }
  return changed;
}

// The fields named by `rows` (each row on one line), from `fields`; true if any changed. A name that is not in
// `fields` is skipped.
template <class S>
bool edit_fields(const std::vector<OptionField<S>>& fields, const std::vector<std::vector<const char*>>& rows, S& s,
                 const char* command, float width = 110.0f) {
  bool changed = false;
  for (const auto& row : rows)
    for (size_t k = 0; k < row.size(); ++k) {
      const OptionField<S>* f = find_field(fields, row[k]);
      if (!f) continue;
      if (k > 0) ImGui::SameLine();
      changed |= edit_field(*f, s, command, width);
    }
  return changed;
}

}  // namespace scr::ui
