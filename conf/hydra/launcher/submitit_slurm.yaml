# Sweeps on a SLURM cluster (`-m hydra/launcher=submitit_slurm`): the sweep is submitted as
# one job array from the login node, one array task per job, and the command waits for them.
# Needs the extra: pip install 'hiprl[submitit]', on the login node and (same venv, shared
# file system) on the compute nodes.
# Hydra validates this file against the plugin's schema of the same name (SlurmQueueConf).
_target_: hydra_plugins.hydra_submitit_launcher.submitit_launcher.SlurmLauncher
submitit_folder: ${hydra.sweep.dir}/.submitit/%j
# hiprl is CPU-only: one task per job, with a core per evaluation worker (eval.workers, as set
# outside the sweep's own values) and no GPU.
timeout_min: 720
cpus_per_task: ${eval.workers}
gpus_per_node: null
tasks_per_node: 1
nodes: 1
mem_gb: 8
name: ${hydra.job.name}
stderr_to_stdout: false
# Cluster-specific: set on the command line, e.g. hydra.launcher.partition=cpu
# hydra.launcher.account=myproject hydra.launcher.qos=normal.
partition: null
account: null
qos: null
# SIGUSR1 this many seconds before the time limit; 0 resubmissions on timeout (an evaluation
# resumes from episodes.partial.jsonl only when rerun into the same run directory).
signal_delay_s: 120
max_num_timeout: 0
# At most this many array tasks run at once.
array_parallelism: 64
# Shell lines run in the sbatch script before the job, e.g. ["module load mesa",
# "export MUJOCO_GL=egl"] (rendering is headless: EGL, Mesa's software renderer on CPU nodes).
setup: null
