# engine/net: the only module (with engine/train) that includes torch headers. Its public header model.h is
# torch-free; Torch is linked privately so its include paths do not leak to the rest of the program.
scr_add_module(net
  SOURCES bench.cpp coord_net.cpp model.cpp
  DEPS scr::core Eigen3::Eigen scr_opencv
  PRIVATE_DEPS ${TORCH_LIBRARIES})
# engine/train includes net's torch-side headers (coord_net.h, model_impl.h).
set(SCR_TORCH_INCLUDE_DIRS ${TORCH_INCLUDE_DIRS} PARENT_SCOPE)
