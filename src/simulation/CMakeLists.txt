# Cases and studies: reads scenes into specs, runs them, writes the results contract's files.
vbi_add_module(simulation
  SOURCES src/scene_input.cpp src/run_case.cpp src/study.cpp src/comparison.cpp src/comfort.cpp src/outputs.cpp src/dft.cpp
          src/vehicle_input.cpp src/road_input.cpp src/bridge_input.cpp src/work_estimate.cpp
          src/motion_input.cpp src/builder_input.cpp src/weight_scaling.cpp src/envelope.cpp src/envelope_kernels.cpp src/csv_number.cpp
          src/sweep.cpp src/task_io.cpp
  PUBLIC_DEPS vbi::scene vbi::coupling vbi::bridges vbi::road vbi::vehicle nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt TBB::tbb)
