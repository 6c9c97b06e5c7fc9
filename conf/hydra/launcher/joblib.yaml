# Parallel local sweeps (`-m hydra/launcher=joblib`): each job of the sweep runs in its own
# joblib (loky) worker process. Needs the extra: pip install 'hiprl[joblib]'.
# Hydra validates this file against the plugin's schema of the same name (JobLibLauncherConf),
# so a mistyped key or value under hydra.launcher fails before any job starts.
_target_: hydra_plugins.hydra_joblib_launcher.joblib_launcher.JoblibLauncher
# Jobs run at once; -1: one per CPU core. A job with eval.workers=W uses W cores of its own,
# so keep n_jobs * eval.workers at most the machine's cores (e.g. n_jobs=2 eval.workers=4 on 8).
n_jobs: -1
# Progress lines from joblib as jobs finish (0: none; above 50 they go to stdout).
verbose: 1
