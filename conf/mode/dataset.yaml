# Render the perception dataset (RGB, depth, per-pixel classes and instances) that the learned
# detector and depth networks train on, from the simulator's scenes, labelled in its vocabulary:
#   python -m hiprl mode=dataset                                                   # kitchens, IQUAD's classes
#   python -m hiprl mode=dataset simulator=house mode.out=outputs/perception_data_eqa   # houses, EQA's classes
# Splits: train (the training rooms: FloorPlan6..30, or the first train_rooms training houses),
# val (the same rooms, other spawn seeds and poses), test (the unseen FloorPlan1..5, or
# house-unseen-0..67). A "room" is one scene: a kitchen, or a whole house. Resolution and renderer
# come from the simulator group (simulator.width=128 simulator.height=128), the sampling seed from
# the top-level `seed`. Options left null take the scene family's defaults (hiprl/perception/scenes.py),
# given here as kitchens / houses. Format, resume and reading: hiprl/perception/dataset.py.
_target_: hiprl.runner.modes.dataset_mode
_partial_: true
out: outputs/perception_data  # the dataset folder; a run on one made with the same options resumes it
frames_per_room: null         # train frames from each training room (1200 / 120: 30,000 either way)
val_frames_per_room: null     # val frames from each training room (40 / 4: 1,000)
test_frames_per_room: null    # test frames from each unseen room (200 / 15: 1,000 / 1,020)
shard_size: 256               # frames per .npz shard (the last shard of a split holds the rest)
looks_per_room: null          # train frames of each room shown in this many looks (16 / 1: a house has one look)
train_rooms: null             # train and val from the first this many training rooms (all 25 / 250 of 648)
rooms: null                   # only these rooms, e.g. [FloorPlan6,FloorPlan1] or [house-train-0,house-unseen-0]; null: all
hires_rgb: false              # also store rgb_hires (simulator.hires_scale x the size), for network.input_scale > 1
progress: true                # show a progress bar
