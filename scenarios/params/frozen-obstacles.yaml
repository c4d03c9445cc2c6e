# teb parameter overrides for `navband optimize --params`: moving obstacles frozen at their t = 0
# positions, as teb_local_planner treats them without include_dynamic_obstacles.
TebLocalPlannerROS:
  include_dynamic_obstacles: false
