# The perception network's training (hiprl.perception.training.PerceptionTrainingConfig).
# Sized to train within about 90 minutes on a 2-core CPU.
seed: 0                       # initial weights, batch order and augmentation
epochs: 5                     # passes over the 30,000 train frames of `mode=dataset`'s defaults (kitchens or houses)
batch_size: 32
learning_rate: 0.002          # Adam's, reached after the warm-up
final_learning_rate: 0.00002  # where the cosine schedule ends
warmup_steps: 200             # linear warm-up from 0
weight_decay: 0.00001
gradient_clip: 5.0            # global gradient norm
class_weight_power: 0.5       # class weights (median frequency / frequency) ** power; 0: plain CE
max_class_weight: 10.0        # cap (and the weight of a class absent from the counted frames)
class_weight_frames: 2000     # training frames, evenly spaced, whose pixels are counted
centre_sigma: 2.0             # pixels: Gaussian around each object centre in the heatmap target
centre_loss_weight: 100.0     # heatmap MSE (mostly zeros, hence the large weight)
offset_loss_weight: 0.05      # offset L1 in pixels over object pixels
depth_loss_weight: 1.0        # L1 on log-depth ...
depth_scale_invariant_weight: 0.5  # ... plus this times the per-image variance of the log-depth error
augmentation:
  flip_probability: 0.5       # horizontal flip of the image and every target
  brightness: 0.25            # factor drawn from 1 +- brightness
  contrast: 0.25
  saturation: 0.3
  hue: 0.05                   # hue turn of up to +- this many turns
network:
  classes: null               # the dataset's: its manifest's class list, background included (21 IQUAD, 31 EQA)
  stem_width: 16              # full-resolution stem
  stage_widths: [32, 48, 96, 128]  # encoder stages, each halving the resolution
  stage_blocks: [1, 2, 2, 2]  # residual blocks per stage
  decoder_widths: [64, 48, 32]     # up-projections, coarsest first
  segmentation_head_blocks: 0 # 3x3 residual blocks at full resolution before the class and instance outputs
  input_scale: 1              # the image read is this times the camera's size (2: rgb_hires, mode.hires_rgb datasets)
  space_to_depth: false       # input_scale > 1: read the image's blocks as channels of a camera-sized image (cheaper)
  output_scale: 1             # masks and depth at this times the camera's size, as sub-pixels (at most input_scale;
                              # 2: a dataset rendered at twice the simulator's size, simulator.height=128 simulator.width=128)
  initial_depth: 2.0          # metres: where the depth output starts
  offset_unit: 8.0            # pixels per unit of the raw offset output
checkpoint_every: 200         # steps (and every epoch's end)
log_every: 20                 # steps averaged into one learning-curve row
loader_workers: 0             # DataLoader processes
threads: 2                    # torch threads: fixed, so that the same command gives the same weights
progress: true
