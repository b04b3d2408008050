target_sources(ft_core PRIVATE
  canvas_warp.cpp
  descriptor.cpp
  hot_loops.cpp
  landmark_tracker.cpp
  photometric.cpp
  pts_io.cpp
  sdm_model.cpp
  sdm_regressor.cpp
  sdm_trainer.cpp
  shape.cpp
  shape_features.cpp
  shape_prior.cpp
  turned_photo.cpp
  view_fit.cpp
  visibility.cpp)
# The descriptor's gradient loops vectorise only when sqrt need not set errno and
# selects need not preserve FP traps; neither changes a computed value.
set_source_files_properties(descriptor.cpp TARGET_DIRECTORY ft_core PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
