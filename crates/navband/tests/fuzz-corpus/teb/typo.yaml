TebLocalPlannerROS:
  min_obstacle_dst: 0.2
