# The MuJoCo kitchen simulator built to AI2-THOR's rules (hiprl.sim).
# 64 x 64 keeps small objects visible from their receptacles' opening poses
# (benchmarks/sim/visibility.md) at about 4x the steps/s of 128 x 128.
_target_: hiprl.sim.kitchen.KitchenSimulator
width: 64
height: 64
modalities: [depth, segmentation]
seg_backend: gl     # gl: depth and masks from one OpenGL frame; raycast: mj_multiRay, no GL
hires_scale: 2      # rgb_hires, rendered only when asked for (perception=learned): this times width x height
# varied: each room its own materials and lights (drawn from its name), each episode's small
# objects their own colour and size (up to 15% larger than their class, where they fit);
# uniform: one palette for every room, class colours and sizes (benchmarks/sim/appearance.md)
appearance: varied
