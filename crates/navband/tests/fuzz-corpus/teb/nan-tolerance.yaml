TebLocalPlannerROS:
  xy_goal_tolerance: .nan
