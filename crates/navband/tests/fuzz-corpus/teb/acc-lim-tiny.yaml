TebLocalPlannerROS:
  acc_lim_x: 1e-300
