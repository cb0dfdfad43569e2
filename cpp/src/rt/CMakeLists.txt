# Real time: the safety helpers, frame admission, the loop clocks, SPSC ring, log thread,
# Supervisor, RigLoop, and the scripted board (ReplayTransport) that runs RigLoop on a stepped
# clock. Above io (RigLoop drives an io::Transport, the Supervisor reads io's calibration);
# control enters as headers only (ControllerT, ControlPeriodT).
softgrip_layer(rt
  SOURCES realtime.cpp log_writer.cpp record_publisher.cpp frame_admission.cpp replay_transport.cpp rig_loop.cpp
  DEPS softgrip_io softgrip_model)
find_package(Threads REQUIRED)  # the log thread, the real-time setup
target_link_libraries(softgrip_rt PUBLIC Threads::Threads)
