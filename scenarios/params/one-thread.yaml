# teb parameter overrides for `navband optimize --params`: the homotopy planner on one thread
# (teb_local_planner measured its 5-class figures single-threaded).
TebLocalPlannerROS:
  enable_multithreading: false
