// The one place that turns a ui::Tool into its unit (the list of tools itself is ui::tool_list()).
#include "studio_tool.h"
#include "training_tool.h"

namespace scr::studio {

std::unique_ptr<StudioTool> make_augment_tool(StudioContext& ctx);    // augment_tool.cpp
std::unique_ptr<StudioTool> make_ransac_tool(StudioContext& ctx);     // ransac_tool.cpp
std::unique_ptr<StudioTool> make_inspector_tool(StudioContext& ctx);  // inspector_tool.cpp
std::unique_ptr<StudioTool> make_live_tool(StudioContext& ctx);       // live_tool.cpp

std::unique_ptr<StudioTool> make_tool(ui::Tool tool, StudioContext& ctx) {
  switch (tool) {  // no default: a ui::Tool without its case is a -Wswitch warning
    case ui::Tool::kTraining:
      return std::make_unique<TrainingTool>(ctx);
    case ui::Tool::kAugment:
      return make_augment_tool(ctx);
    case ui::Tool::kRansac:
      return make_ransac_tool(ctx);
    case ui::Tool::kInspector:
      return make_inspector_tool(ctx);
    case ui::Tool::kLive:
      return make_live_tool(ctx);
  }
  return nullptr;
}

}  // namespace scr::studio
