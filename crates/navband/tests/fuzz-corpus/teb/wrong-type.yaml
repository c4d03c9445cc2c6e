TebLocalPlannerROS:
  max_vel_x: fast
