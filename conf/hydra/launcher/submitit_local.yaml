# Sweeps through submitit's local executor (`-m hydra/launcher=submitit_local`): every job of
# the sweep starts at once as its own process on this machine, with submitit's logs, pickled
# results and timeout under ${hydra.sweep.dir}/.submitit/. Mainly a dry run of a SLURM sweep
# without a cluster. Needs the extra: pip install 'hiprl[submitit]'.
# Hydra validates this file against the plugin's schema of the same name (LocalQueueConf).
_target_: hydra_plugins.hydra_submitit_launcher.submitit_launcher.LocalLauncher
submitit_folder: ${hydra.sweep.dir}/.submitit/%j
# A job still running after this many minutes is stopped (200 evaluation episodes take
# about 10 to 20 minutes on one core; training takes hours: raise it for mode=train).
timeout_min: 720
tasks_per_node: 1
nodes: 1
name: ${hydra.job.name}
stderr_to_stdout: false
