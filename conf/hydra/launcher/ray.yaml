# Sweeps on Ray (`-m hydra/launcher=ray`): each job of the sweep is one Ray task. By default
# a local Ray instance is started on this machine and stopped when the sweep ends; set
# hydra.launcher.ray.init.address=auto (or ray://HEAD:10001) to use a running cluster, whose
# nodes need hiprl installed the same way. Needs the extra: pip install 'hiprl[ray]'.
# Hydra validates this file against the plugin's schema of the same name (RayLauncherConf).
_target_: hydra_plugins.hydra_ray_launcher.ray_launcher.RayLauncher
ray:
  # Arguments of ray.init().
  init:
    address: null
    # Cores of the local instance; null: all of this machine's (leave null to join a cluster).
    num_cpus: null
    include_dashboard: false
  # Arguments of ray.remote() for each job: the cores one job holds (one per eval.worker, as
  # set outside the sweep's own values), so Ray runs at most cores / eval.workers jobs at once.
  remote:
    num_cpus: ${eval.workers}
