# The multi-room houses EQA asks about (hiprl.sim.house): the kitchens' agent rules and cameras.
# The evaluation names the house of each episode (house-train-0..647, house-unseen-0..67).
_target_: hiprl.sim.house.HouseSimulator
width: 64
height: 64
modalities: [depth, segmentation]
seg_backend: gl     # gl: depth and masks from one OpenGL frame; raycast: mj_multiRay, no GL
hires_scale: 2      # rgb_hires, rendered only when asked for (perception=learned): this times width x height
