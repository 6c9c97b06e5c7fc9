# The paper's Navigator: it knows only the free space it has observed, mapped from depth.
_target_: hiprl.controllers.navigator.NavigationConfig
mode: mapped
floor_max_height: 0.05      # metres: depth points below this are floor
obstacle_min_height: 0.15
obstacle_max_height: 1.3    # above it, furniture hangs over the floor (upper cabinets)
min_obstacle_points: 2      # per cell and view, before a cell counts as occupied
depth_stride: 2             # map every n-th pixel row and column
max_range: 5.0              # metres: depth further away is not mapped
max_replans: 40
