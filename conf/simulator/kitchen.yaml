# The MuJoCo kitchen simulator built to AI2-THOR's rules (hiprl.sim).
_target_: hiprl.sim.kitchen.KitchenSimulator
width: 128
height: 128
modalities: [depth, segmentation]
